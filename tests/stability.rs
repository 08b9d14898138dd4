//! `shadelab stability`: the numeric sweep finds no fault in any variant, the highlight a tessellation keeps
//! behaves as the lecture says, and the quick report runs end to end.

mod common;

use common::with_gpu;
use shadelab::stability::{cases, sweep};

#[test]
fn no_variant_produces_a_non_finite_negative_or_impossible_pixel_on_any_hostile_input() {
    with_gpu(|ctx| {
        let all = cases::cases(false);
        let results = sweep::run(ctx, &all, (64, 48), || {}).expect("the sweep renders");
        assert_eq!(results.len(), all.len() * 15);
        let faults: Vec<String> = results
            .iter()
            .filter(|r| !r.clean())
            .map(|r| {
                format!(
                    "{} {}: {} non-finite, {} negative, {} above {:.3e} (max {:.3e})",
                    r.case, r.variant, r.non_finite, r.negative, r.above_bound, r.bound, r.max_value
                )
            })
            .collect();
        assert!(faults.is_empty(), "{} faults:\n{}", faults.len(), faults.join("\n"));
        // The sweep can see a fault: the largest allowed colours reach far above 1.
        assert!(results.iter().any(|r| r.max_value > 1.0e5), "no case lit anything brightly");
    });
}
