//! Progress reporting and thread-count rules.

use super::*;

fn progress_calls(threads: usize, n: usize) -> (Vec<(usize, usize)>, Vec<Status>) {
    let calls = Mutex::new(Vec::new());
    let cases: Vec<i64> = (0..n as i64).collect();
    let outcomes = Batch::new()
        .threads(Some(threads))
        .progress(|done, total| calls.lock().unwrap().push((done, total)))
        .run(
            &cases,
            || Ok(()),
            |_, &k| {
                assert!(k % 7 != 3, "panics on k = 3 mod 7");
                if k % 5 == 4 {
                    return Err(kane::EvalError::InvalidParameter {
                        context: "test".into(),
                        name: "k",
                        value: k as f64,
                        reason: "fails on 4 mod 5",
                    }
                    .into());
                }
                Ok(k)
            },
        )
        .unwrap();
    (
        calls.into_inner().unwrap(),
        outcomes.iter().map(Outcome::status).collect(),
    )
}

#[test]
fn progress_counts_to_n_once_per_case_in_order() {
    for threads in THREADS {
        for n in [0, 1, 2, 3, 50] {
            let (calls, status) = progress_calls(threads, n);
            let expected: Vec<(usize, usize)> = (1..=n).map(|k| (k, n)).collect();
            assert_eq!(calls, expected, "{threads} threads, {n} cases");
            assert_eq!(status.len(), n);
            if n == 50 {
                assert!(status.contains(&Status::Panicked) && status.contains(&Status::Failed));
            }
        }
    }
}

#[test]
fn a_panicking_progress_callback_is_dropped_and_the_runs_go_on() {
    let calls = AtomicUsize::new(0);
    let cases: Vec<u32> = (0..20).collect();
    let outcomes = Batch::new()
        .threads(Some(2))
        .progress(|done, _| {
            calls.fetch_add(1, Ordering::Relaxed);
            assert!(done < 5, "progress bar broke");
        })
        .run(&cases, || Ok(()), |_, &k| Ok(2 * k))
        .unwrap();
    // Calls 1..=4 return, call 5 panics, and then none is made.
    assert_eq!(calls.load(Ordering::Relaxed), 5);
    let values: Vec<u32> = outcomes.iter().map(|o| *o.value().unwrap()).collect();
    assert_eq!(values, (0..20).map(|k| 2 * k).collect::<Vec<_>>());
}

#[test]
fn zero_threads_is_refused_and_an_empty_batch_is_empty() {
    let cases = [1.0];
    let err = Batch::new()
        .threads(Some(0))
        .run(&cases, || Ok(()), |_, &x: &f64| Ok(x))
        .unwrap_err();
    assert_eq!(err, BatchError::ZeroThreads);
    assert!(err.to_string().contains("at least 1"));
    let empty: [f64; 0] = [];
    let outcomes = Batch::new()
        .threads(Some(4))
        .run(&empty, || Ok(()), |_, &x: &f64| Ok(x))
        .unwrap();
    assert!(outcomes.is_empty());
    // None: rayon's default count.
    let outcomes = Batch::new()
        .run(&[1.0, 2.0, 3.0], || Ok(()), |_, &x: &f64| Ok(x * x))
        .unwrap();
    let values: Vec<f64> = outcomes.iter().map(|o| *o.value().unwrap()).collect();
    assert_eq!(values, [1.0, 4.0, 9.0]);
}
