use std::time::Instant;
use xbsc_diffuse::*;

fn main() {
    let n: u32 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(700);
    let mut c = Constraints::new(n, n, 3).unwrap();
    let s = n as f64 / 700.0;
    for k in 0..12 {
        let cx = (100.0 + 45.0 * k as f64) * s;
        let cy = (150.0 + 37.0 * ((k * 7) % 11) as f64) * s;
        let r = (30.0 + 10.0 * (k % 5) as f64) * s;
        let pts: Vec<(f64, f64)> = (0..200)
            .map(|i| {
                let t = i as f64 / 200.0 * std::f64::consts::TAU;
                (cx + r * t.cos(), cy + r * t.sin())
            })
            .collect();
        let l: Vec<_> = (0..200)
            .map(|i| Some([k as f32 / 12.0, i as f32 / 200.0, 0.3, 1.0]))
            .collect();
        let rr: Vec<_> = (0..200)
            .map(|_| Some([0.9, 0.1 * (k % 3) as f32, 0.5, 1.0]))
            .collect();
        c.draw_polyline(&pts, &l, &rr, true);
    }
    let line: Vec<(f64, f64)> = (0..100)
        .map(|i| {
            (
                20.0 * s + i as f64 * 6.5 * s,
                650.0 * s - (i as f64 * 0.1).sin() * 40.0 * s,
            )
        })
        .collect();
    let l: Vec<_> = (0..100)
        .map(|i| Some([0.0, 0.0, i as f32 / 100.0, 1.0]))
        .collect();
    c.draw_polyline(&line, &l, &[], false);
    println!("fixed {}", c.fixed_count());
    for method in [Method::Multigrid] {
        let o = SolveOptions::DEFAULT
            .with_method(method)
            .with_max_iterations(5000);
        let t = Instant::now();
        let sol = solve(&c, &o, None).unwrap();
        println!(
            "{method:?}: {:.1} ms {:?}",
            t.elapsed().as_secs_f64() * 1e3,
            sol.stats
        );
        if method == Method::Multigrid {
            let mut solver = Solver::new(n, n, 3).unwrap();
            let t = Instant::now();
            let again = solver.solve(&c, &o, Some(&sol.values)).unwrap();
            println!(
                "warm same: {:.1} ms {:?}",
                t.elapsed().as_secs_f64() * 1e3,
                again.stats
            );
            let t = Instant::now();
            let _ = solver.solve(&c, &o, None).unwrap();
            println!("reuse cold: {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
            let rgba: Vec<u8> = sol
                .values
                .chunks(3)
                .flat_map(|p| {
                    [p[0], p[1], p[2]]
                        .map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
                        .into_iter()
                        .chain([255])
                })
                .collect();
            std::fs::write("/tmp/probe.rgba", &rgba).unwrap();
        }
    }
}
