//! File to centerline CSV: load, topology, sections, write. The colon at every size, and
//! the paper's helix at a million triangles.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lumen_benches::{fixture, label, Fixture, COLON_SIZES};
use lumen_centerline::{extract_with_topology, Method, Options};
use lumen_io::{write_centerline, InputCounts};
use lumen_mesh::Topology;

fn run(path: &std::path::Path, out: &std::path::Path, method: Method) {
    let mesh = lumen_io::read_mesh(path).unwrap();
    let topology = Topology::build(&mesh).unwrap();
    let options = Options { method, ..Options::default() };
    let centerline = extract_with_topology(&mesh, &topology, &options).unwrap();
    let input = InputCounts::of(&mesh, None);
    write_centerline(out, &centerline, &input).unwrap();
}

fn end_to_end(c: &mut Criterion) {
    let out = std::env::temp_dir().join(format!("lumen-bench-e2e-{}.csv", std::process::id()));
    let mut group = c.benchmark_group("end_to_end");
    group.sample_size(10);
    let cases = COLON_SIZES
        .iter()
        .map(|&n| (Fixture::Colon, n))
        .chain([(Fixture::StructuredHelix, 1_000_000), (Fixture::IrregularHelix, 1_000_000)]);
    for (kind, n) in cases {
        let path = fixture(kind, n, "ply");
        group.throughput(Throughput::Elements(n as u64));
        for method in [Method::Paper, Method::Planar] {
            group.bench_function(format!("{kind:?}/{method}/{}", label(n)), |b| {
                b.iter(|| run(&path, &out, method))
            });
        }
    }
    group.finish();
    let _ = std::fs::remove_file(&out);
}

criterion_group!(benches, end_to_end);
criterion_main!(benches);
