//! A list of inputs shared among the tasks of a job array (Slurm's `--array`).

use crate::PipelineError;

/// The `part`-th of `parts` shares of `items`: contiguous runs whose lengths differ by at
/// most one, so every item is in exactly one share and the shares keep the list's order.
pub fn share<T>(items: &[T], parts: usize, part: usize) -> Result<&[T], PipelineError> {
    if parts == 0 {
        return Err(PipelineError::Option {
            option: "--num-parts",
            value: parts.to_string(),
            message: "must be at least 1",
        });
    }
    if part >= parts {
        return Err(PipelineError::Option {
            option: "--part-id",
            value: part.to_string(),
            message: "must be below --num-parts (ids count from 0)",
        });
    }
    let bound = |k: usize| k * items.len() / parts;
    Ok(&items[bound(part)..bound(part + 1)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_cover_every_item_once_in_order() {
        for n in 0..40usize {
            let items: Vec<usize> = (0..n).collect();
            for parts in 1..12 {
                let joined: Vec<usize> =
                    (0..parts).flat_map(|k| share(&items, parts, k).unwrap().to_vec()).collect();
                assert_eq!(joined, items, "{n} items in {parts} parts");
                let lens: Vec<usize> =
                    (0..parts).map(|k| share(&items, parts, k).unwrap().len()).collect();
                assert!(lens.iter().max().unwrap() - lens.iter().min().unwrap() <= 1, "{lens:?}");
            }
        }
    }

    #[test]
    fn bad_part_numbers_are_errors() {
        let items = [1, 2, 3];
        assert!(matches!(
            share(&items, 0, 0),
            Err(PipelineError::Option { option: "--num-parts", .. })
        ));
        assert!(matches!(
            share(&items, 3, 3),
            Err(PipelineError::Option { option: "--part-id", .. })
        ));
    }
}
