//! STO (§4.4.1) on costs with known minima: the accepted candidate is the
//! cheapest of each iteration and only when strictly cheaper, the current
//! cost never rises, patience stops a run, the noise is the configured
//! Gaussian, and a run serialised mid-way resumes bit-identically.

use o2a_learners::sto::{Outcome, Sequence, Sto, StoState};

fn quadratic(target: f64) -> impl FnMut(&Sequence) -> Result<Outcome, o2a_learners::LearnError> {
    move |s: &Sequence| {
        let c: f64 = s.iter().flatten().map(|v| (v - target).powi(2)).sum();
        Ok(Outcome {
            cost: c,
            completion: -c,
        })
    }
}

fn params(iterations: usize) -> Sto {
    Sto {
        candidates: 8,
        noise_std: 0.1,
        iterations,
        patience: 1000,
        bound: 10.0,
    }
}

fn run_to_end(sto: &Sto, s: &mut StoState) {
    let mut f = quadratic(1.0);
    while !sto.finished(s) {
        sto.iterate(s, &mut f).unwrap();
    }
}

#[test]
fn each_iteration_keeps_the_cheapest_candidate_only_when_cheaper() {
    let sto = params(30);
    let mut f = quadratic(1.0);
    let mut s = sto.start(vec![vec![0.0; 3]; 4], 7, &mut f).unwrap();
    assert_eq!(s.initial.cost, 12.0); // 4 x 3 entries, each (0 - 1)^2
    let mut prev = s.current.cost;
    while !sto.finished(&s) {
        let before = s.candidate.clone();
        let i = s.iterations.len();
        // the candidates it will draw, recomputed from their streams
        let drawn: Vec<Sequence> = (0..sto.candidates).map(|j| sto.perturb(&s, i, j)).collect();
        sto.iterate(&mut s, &mut f).unwrap();
        let rec = s.iterations.last().unwrap();
        let costs: Vec<f64> = drawn.iter().map(|c| f(c).unwrap().cost).collect();
        assert_eq!(
            rec.candidates.iter().map(|o| o.cost).collect::<Vec<_>>(),
            costs
        );
        let (jmin, cmin) =
            costs.iter().enumerate().fold(
                (0, f64::INFINITY),
                |a, (j, &c)| if c < a.1 { (j, c) } else { a },
            );
        if cmin < prev {
            assert!(rec.accepted);
            assert_eq!(s.candidate, drawn[jmin]);
            assert_eq!(s.current.cost, cmin);
        } else {
            assert!(!rec.accepted);
            assert_eq!(s.candidate, before);
        }
        assert!(s.current.cost <= prev);
        prev = s.current.cost;
    }
    assert_eq!(s.executions, 1 + 30 * 8);
    // 30 iterations of 8 draws at std 0.1 bring 12 entries from 0 most of
    // the way to 1.
    assert!(s.current.cost < 3.0, "cost {}", s.current.cost);
}

#[test]
fn the_noise_is_zero_mean_with_the_configured_std() {
    let sto = Sto {
        noise_std: 0.25,
        ..params(1)
    };
    let mut f = quadratic(0.0);
    let s = sto.start(vec![vec![0.0; 50]; 40], 1, &mut f).unwrap();
    let draws: Vec<f64> = (0..8)
        .flat_map(|j| sto.perturb(&s, 0, j).into_iter().flatten())
        .collect();
    let n = draws.len() as f64;
    let mean = draws.iter().sum::<f64>() / n;
    let std = (draws.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    // 16000 draws: the mean's standard error is 0.002, the std's 0.0014.
    assert!(mean.abs() < 0.01, "mean {mean}");
    assert!((std - 0.25).abs() < 0.006, "std {std}");
    // different candidates and iterations draw different noise
    assert_ne!(sto.perturb(&s, 0, 0), sto.perturb(&s, 0, 1));
    assert_ne!(sto.perturb(&s, 0, 0), sto.perturb(&s, 1, 0));
    assert_eq!(sto.perturb(&s, 2, 3), sto.perturb(&s, 2, 3));
}

#[test]
fn patience_stops_a_run_that_finds_nothing_cheaper() {
    let sto = Sto {
        patience: 3,
        ..params(100)
    };
    // every candidate costs as much as the initial one
    let mut flat = |_: &Sequence| {
        Ok(Outcome {
            cost: 1.0,
            completion: 0.0,
        })
    };
    let mut s = sto.start(vec![vec![0.0]], 0, &mut flat).unwrap();
    while !sto.finished(&s) {
        sto.iterate(&mut s, &mut flat).unwrap();
    }
    assert_eq!(s.iterations.len(), 3);
    assert!(s.iterations.iter().all(|r| !r.accepted));
}

#[test]
fn a_run_serialised_midway_resumes_bit_identically() {
    let sto = params(12);
    let mut f = quadratic(1.0);
    let mut whole = sto.start(vec![vec![0.0; 2]; 3], 42, &mut f).unwrap();
    run_to_end(&sto, &mut whole);

    let mut part = sto.start(vec![vec![0.0; 2]; 3], 42, &mut f).unwrap();
    for _ in 0..5 {
        sto.iterate(&mut part, &mut f).unwrap();
    }
    let bytes = bincode::serialize(&part).unwrap();
    drop(part);
    let mut resumed: StoState = bincode::deserialize(&bytes).unwrap();
    run_to_end(&sto, &mut resumed);
    assert_eq!(resumed, whole);

    // another seed explores differently
    let mut other = sto.start(vec![vec![0.0; 2]; 3], 43, &mut f).unwrap();
    run_to_end(&sto, &mut other);
    assert_ne!(other.candidate, whole.candidate);
}

#[test]
fn bad_parameters_are_refused() {
    let mut f = quadratic(0.0);
    for bad in [
        Sto {
            candidates: 0,
            ..params(1)
        },
        Sto {
            noise_std: 0.0,
            ..params(1)
        },
        Sto {
            patience: 0,
            ..params(1)
        },
    ] {
        assert!(bad.start(vec![vec![0.0]], 0, &mut f).is_err());
    }
}
