//! `lumen validate`: the paper's helix validation (its Tables 1 and 2, and Figure 10).

use std::path::PathBuf;

use anyhow::{Context, Result};
use lumen_centerline::{extract, Centerline, Method, Options};
use lumen_synth::{
    centerline_error, circle_fit_xy, irregular_helix, pitch_fit, structured_helix, HelixParams,
    Tube,
};
use rayon::prelude::*;

use crate::exit::BadInput;
use crate::progress::Progress;
use lumen_render::{sweep_svg, Series};

/// Arguments of `lumen validate`.
#[derive(clap::Args)]
#[command(after_help = "Examples:\n  lumen validate\n  lumen validate --max-triangles 200000\n  \
                        lumen validate --plot sweep.svg\n  lumen validate --markdown > tables.md")]
pub struct Args {
    /// Largest mesh in the density sweep.
    #[arg(long, default_value_t = 1_000_000)]
    max_triangles: usize,
    /// Also draw the density sweep as an SVG plot like the paper's Figure 10: error in % of
    /// r against triangles, log-log, one series per method (irregular helix).
    #[arg(long, value_name = "SVG")]
    plot: Option<PathBuf>,
    /// Print the tables as Markdown (for docs/accuracy.md).
    #[arg(long)]
    markdown: bool,
    /// No progress spinner.
    #[arg(short, long)]
    quiet: bool,
}

/// One row of a table: a helix, its mesh, and how well the centerline recovers it.
struct Row {
    kind: &'static str,
    params: HelixParams,
    triangles: usize,
    centerlines: Vec<Centerline>,
    tube: Tube,
}

pub fn run(args: Args) -> Result<()> {
    if let Some(plot) = args.plot.as_ref().filter(|p| p.extension() != Some("svg".as_ref())) {
        return Err(
            BadInput(format!("--plot {}: the plot is SVG, name it .svg", plot.display())).into()
        );
    }
    // Table 1 varies a at b = 12, Table 2 varies b at a = 25, each at several densities.
    let table1: Vec<HelixParams> =
        [(15.0, 20_000), (20.0, 30_000), (25.0, 40_000), (30.0, 50_000), (35.0, 60_000)]
            .into_iter()
            .map(|(a, triangles)| HelixParams { a, b: 12.0, triangles, ..HelixParams::default() })
            .collect();
    let table2: Vec<HelixParams> =
        [(6.0, 20_000), (9.0, 30_000), (12.0, 40_000), (15.0, 50_000), (18.0, 60_000)]
            .into_iter()
            .map(|(b, triangles)| HelixParams { a: 25.0, b, triangles, ..HelixParams::default() })
            .collect();
    let sweep: Vec<HelixParams> =
        [5_000, 10_000, 20_000, 50_000, 100_000, 200_000, 500_000, 1_000_000]
            .into_iter()
            .filter(|&t| t <= args.max_triangles)
            .map(|triangles| HelixParams { triangles, ..HelixParams::default() })
            .collect();

    println!("3D-MCE validation on helical tubes r(t) = (a cos t, a sin t, b t), tube radius 5, 2 turns.");
    println!("a_hat: Levenberg-Marquardt circle fit of the XY projection; b_hat: rise per radian");
    println!("(rise per revolution / 2 pi). Errors: distance to the true centerline in % of r;");
    println!("core excludes points within 2 r of either end. Intervals are 95% confidence.\n");
    const SWEEP: &str = "Figure 10: density sweep (a = 25, b = 12)";
    for (title, set) in [
        ("Table 1: varying a (b = 12)", &table1),
        ("Table 2: varying b (a = 25)", &table2),
        (SWEEP, &sweep),
    ] {
        let progress = Progress::start(format!("{title}: meshing and extracting"), args.quiet);
        let rows = rows(set)?;
        drop(progress);
        println!("{}{title}", if args.markdown { "### " } else { "" });
        print_rows(&rows, args.markdown);
        println!();
        if let (Some(path), SWEEP) = (&args.plot, title) {
            let svg = sweep_svg(
                "Density sweep, irregular helix (a = 25, b = 12, r = 5): error against triangles",
                &sweep_series(&rows),
            );
            lumen_io::write_atomic(path, |w| w.write_all(svg.as_bytes()))
                .with_context(|| format!("writing {}", path.display()))?;
            println!("plot -> {}", path.display());
        }
    }
    Ok(())
}

/// Per method, the irregular (CT-like) helix's mean and 95th percentile error over the sweep.
fn sweep_series(rows: &[Row]) -> Vec<Series> {
    // Okabe-Ito vermillion and blue, told apart by colour-blind readers too.
    [(Method::Paper, "paper", [213, 94, 0]), (Method::Planar, "planar (default)", [0, 114, 178])]
        .into_iter()
        .map(|(method, name, colour)| {
            let points = rows
                .iter()
                .filter(|row| row.kind == "irregular")
                .flat_map(|row| {
                    row.centerlines.iter().filter(|cl| cl.method == method).map(|cl| {
                        let errors =
                            centerline_error(&cl.points, &row.tube.truth, 2.0 * row.params.radius);
                        [row.triangles as f64, 100.0 * errors.all.mean, 100.0 * errors.all.p95]
                    })
                })
                .collect();
            Series { name: name.to_string(), colour, points }
        })
        .collect()
}

fn rows(set: &[HelixParams]) -> Result<Vec<Row>> {
    let jobs: Vec<(&'static str, HelixParams)> = ["structured", "irregular"]
        .into_iter()
        .flat_map(|k| set.iter().map(move |p| (k, p.clone())))
        .collect();
    jobs.into_par_iter()
        .map(|(kind, params)| {
            let tube = if kind == "structured" {
                structured_helix(&params)?
            } else {
                irregular_helix(&params)?
            };
            let centerlines = [Method::Paper, Method::Planar]
                .into_iter()
                .map(|method| extract(&tube.mesh, &Options { method, ..Options::default() }))
                .collect::<Result<_, _>>()?;
            Ok(Row { kind, triangles: tube.mesh.face_count(), params, centerlines, tube })
        })
        .collect()
}

const COLUMNS: [&str; 12] = [
    "mesh",
    "method",
    "a",
    "b",
    "triangles",
    "a_hat",
    "b_hat",
    "mean_%r",
    "p95_%r",
    "max_%r",
    "coremax%r",
    "coverage",
];

/// The table, aligned as text or as Markdown.
fn print_rows(rows: &[Row], markdown: bool) {
    let line = |cells: &[String]| {
        if markdown {
            println!("| {} |", cells.join(" | "));
        } else {
            let widths = [-10, -6, 6, 6, 9, 20, 20, 8, 8, 8, 9, 9];
            let padded: Vec<String> = cells
                .iter()
                .zip(widths)
                .map(|(c, w): (&String, i32)| match w < 0 {
                    true => format!("{c:<0$}", (-w) as usize),
                    false => format!("{c:>0$}", w as usize),
                })
                .collect();
            println!("{}", padded.join(" "));
        }
    };
    line(&COLUMNS.map(String::from));
    if markdown {
        println!("|{}", "---|".repeat(COLUMNS.len()));
    }
    for row in rows {
        for centerline in &row.centerlines {
            let points = &centerline.points;
            let errors = centerline_error(points, &row.tube.truth, 2.0 * row.params.radius);
            let circle = circle_fit_xy(points);
            let pitch = pitch_fit(points, circle.center);
            line(&[
                row.kind.to_string(),
                centerline.method.name().to_string(),
                format!("{:.2}", row.params.a),
                format!("{:.2}", row.params.b),
                row.triangles.to_string(),
                format!("{:.4} ± {:.4}", circle.radius, circle.radius_ci95),
                format!("{:.4} ± {:.4}", pitch.b, pitch.b_ci95),
                format!("{:.3}", 100.0 * errors.all.mean),
                format!("{:.3}", 100.0 * errors.all.p95),
                format!("{:.3}", 100.0 * errors.all.max),
                format!("{:.3}", 100.0 * errors.core.max),
                format!("{:.2}%", 100.0 * errors.coverage),
            ]);
        }
    }
}
