//! Engine and `play` throughput: simulated seconds per wall second on one core.
//! WLTC 3b and 100 × UDDS at dt 0.1 s, full model (sun, surfaces, HVAC loop, economy).

use cabin::config::Config;
use cabin::cycle;
use cabin::engine::Engine;
use cabin::output::csv::CsvWriter;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

fn run(cycle: &cabin::cycle::Cycle, csv: bool) -> f64 {
    let mut e = Engine::new(Config::default(), cycle.clone()).unwrap();
    let mut w = CsvWriter::new(std::io::sink()).unwrap();
    let mut next_row = 0.0;
    while !e.finished() {
        let t = e.time_s();
        e.advance();
        if csv && t + 1e-9 >= next_row {
            w.write(&e.signals()).unwrap();
            next_row += 1.0;
        }
    }
    black_box(e.summary(0.0)).t_cabin_final_c
}

fn bench(c: &mut Criterion) {
    let wltc = cycle::load("wltc3b", Path::new(".")).unwrap();
    let udds100 = cycle::load("udds", Path::new(".")).unwrap().repeated(100);
    let mut g = c.benchmark_group("play");
    g.sample_size(10);
    for (name, cyc) in [("wltc3b", &wltc), ("udds_x100", &udds100)] {
        // Throughput in simulated seconds (reported as "elements").
        g.throughput(Throughput::Elements(cyc.duration_s() as u64));
        g.bench_function(format!("{name}/engine+summary"), |b| {
            b.iter(|| run(cyc, false))
        });
        g.bench_function(format!("{name}/with_1hz_csv"), |b| {
            b.iter(|| run(cyc, true))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
