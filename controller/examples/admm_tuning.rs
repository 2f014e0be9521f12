//! Scratch: ADMM iterations on recorded QPs for several settings (not a test).
use std::time::Duration;
use controller::dims::*;
use controller::qp::QpSolution;
use controller::*;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(30);
    let config = MpcConfig { horizon_steps: n, ..MpcConfig::default() };
    let dt = config.cycle_time;
    let neutral = AxisVector::from_column_slice(&config.neutral[..8]);
    let settings = AdmmSettings { max_iterations: 1000, ..AdmmSettings::default() };
    let mut mpmca = Mpmca::new(config, StandInModel::new(neutral), Box::new(AdmmSolver::new(settings, n)), neutral).unwrap();
    let clock = ManualClock::new(Duration::ZERO);
    let (mut q, mut v) = (neutral, AxisVector::zeros());
    let mut pred = vec![OutputVector::zeros(); n];
    let mut qps = Vec::new();
    let mut its = Vec::new();
    for cycle in 0..200 {
        let t = cycle as f64 * dt;
        for (k, p) in pred.iter_mut().enumerate() {
            let tk = t + k as f64 * dt;
            *p = OutputVector::new(4.0 * (0.9 * tk).sin(), 5.0 * (0.5 * tk).sin().signum(), 9.81 + 3.0 * (1.3 * tk).sin(), 0.5 * (0.7 * tk).sin(), 0.5 * (1.1 * tk).cos(), 0.6 * (0.4 * tk).sin());
        }
        let input = CycleInput { position: q, velocity: v, reference: pred[0], reference_prediction: &pred };
        let out = mpmca.step(&input, &clock, None).unwrap();
        its.push((out.report.iterations, out.report.factorisations, out.report.status));
        q = AxisVector::from(out.setpoint.position);
        v = AxisVector::from(out.setpoint.velocity);
        if cycle % 50 == 30 { qps.push((mpmca.last_qp().clone(), mpmca.plan().clone())); }
    }
    let mut it_sorted: Vec<usize> = its.iter().map(|x| x.0).collect();
    it_sorted.sort();
    println!("in-loop iterations p50 {} p90 {} p99 {} max {}", it_sorted[it_sorted.len()/2], it_sorted[it_sorted.len()*9/10], it_sorted[it_sorted.len()*99/100], it_sorted.last().unwrap());
    println!("first 40: {:?}", &its[..40].iter().map(|x| x.0).collect::<Vec<_>>());
    for rho in [1e-2, 1e-1, 1.0] {
        for refac in [1, 5] {
            let mut tot = Vec::new();
            for (qp, _plan) in &qps {
                let s = AdmmSettings { rho, max_iterations: 2000, max_refactorisations: refac, ..AdmmSettings::default() };
                let mut solver = AdmmSolver::new(s, n);
                let mut sol = QpSolution::zeros(n);
                let r = solver.solve(qp, &mut sol, &clock, None);
                tot.push((r.iterations, r.factorisations, format!("{:?}", r.status).chars().next().unwrap(), (solver.rho()*1e4).round()/1e4));
            }
            println!("cold rho {rho:e} refac {refac}: {:?}", tot);
            if rho == 1e-2 && refac == 1 {
                for (qp, _) in &qps {
                    let mut sol = QpSolution::zeros(n);
                    let r = ClarabelSolver::default().solve(qp, &mut sol, &clock, None);
                    println!("  clarabel {:?} it {}", r.status, r.iterations);
                }
            }
        }
    }
}
