//! A CT-sized label volume to a centerline: reading (.nii.gz inflated, .nii mapped), the
//! surface, and the whole job, on the 512 x 512 x 400 colon of `lumen bench --volume`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lumen_benches::volume_fixture;
use lumen_centerline::{extract_tree, Options};
use lumen_volume::{read_volume, surface, ReadOptions, Selection};

fn volume(c: &mut Criterion) {
    let mut group = c.benchmark_group("volume");
    group.sample_size(10);
    let label = Selection::Label { value: 1, layer: 0 };
    for ext in ["nii.gz", "nii"] {
        let path = volume_fixture(ext);
        group.throughput(Throughput::Elements(512 * 512 * 400));
        group.bench_function(format!("read/{ext}"), |b| {
            b.iter(|| read_volume(&path, &ReadOptions::default()).unwrap())
        });
        group.bench_function(format!("end_to_end/{ext}"), |b| {
            b.iter(|| {
                let v = read_volume(&path, &ReadOptions::default()).unwrap();
                extract_tree(&surface(&v, &label).unwrap(), &Options::default()).unwrap()
            })
        });
    }
    let v = read_volume(&volume_fixture("nii"), &ReadOptions::default()).unwrap();
    group.bench_function("surface", |b| b.iter(|| surface(&v, &label).unwrap()));
    group.finish();
}

criterion_group!(benches, volume);
criterion_main!(benches);
