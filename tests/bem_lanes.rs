//! The CPU's batched BEM solve (`kernel::bem::solve_batch`, eight elements in vector lanes,
//! with AVX2 where the CPU has it) against the one-element solve the shader twins: the same
//! bits in every lane, for every element of the NREL 5-MW over inflows from parked to beyond
//! cut-out, pitch from −10° to 35°, and the propeller-brake region, in batches of mixed radii
//! and in batches of outboard elements only (where the saturated hub loss is skipped), with
//! cold, warm-started and failed-hint lanes mixed in one batch (each lane stops at its own
//! step). The batch finds its polar cells through the bin index (`kernel::polar_index`), the
//! one-element solve by the shader's binary search. So the lanes change how many elements are
//! solved at once, never a result.

use gale::kernel::bem::{
    BemRotor, ElementInflow, ElementLanes, ElementSolution, LANES, solve_batch,
    solve_batch_portable, solve_element,
};

fn bits(s: &ElementSolution) -> [u32; 7] {
    [
        s.phi.to_bits(),
        s.ind.a.to_bits(),
        s.ind.ap.to_bits(),
        s.ind.cn.to_bits(),
        s.ind.ct.to_bits(),
        s.f_n.to_bits(),
        s.f_t.to_bits(),
    ]
}

#[test]
fn batched_solve_gives_the_scalar_bits_in_every_lane() {
    let m = gale::model::build(
        &gale::turbine::Turbine::nrel5mw(),
        &gale::model::StepSettings::default(),
    )
    .expect("model");
    let p = &m.params;
    let rotor = BemRotor::of(p);
    let n = m.elements.len();
    // A fixed linear congruential sequence: reproducible inputs without a dependency.
    let mut state = 0x2545_f491u32;
    let mut next = || {
        state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (state >> 8) as f32 / (1u32 << 24) as f32
    };
    // Outboard elements, whose hub-loss factor is saturated in every lane (its exp and acos
    // are then skipped), fill every second batch.
    let outboard: Vec<usize> = (0..n).filter(|&i| m.elements[i].r > 20.0).collect();
    assert!(outboard.len() > 4);
    let mut cases = 0;
    for batch in 0..400 {
        let mut lanes = ElementLanes::<LANES>::one(&m.elements[0], &ElementInflow::default());
        let mut inputs = Vec::new();
        for l in 0..LANES {
            let pick = (next() * n as f32) as usize % n;
            let el = if batch % 2 == 0 {
                m.elements[pick]
            } else {
                m.elements[outboard[pick % outboard.len()]]
            };
            let mut inflow = ElementInflow {
                vx: -5.0 + 35.0 * next(),
                vy: -10.0 + 100.0 * next(),
                theta: el.twist + (-10.0 + 45.0 * next()).to_radians(),
                hint: f32::NAN,
            };
            // Lanes of every kind in one batch: cold, warm near the root (the usual case),
            // and a hint far off (its bracket fails and the lane starts cold).
            let pick_hint = next();
            if pick_hint > 0.25 {
                let cold = solve_element(&el, &m.polars, &rotor, &inflow);
                inflow.hint = if pick_hint > 0.75 {
                    -0.7 + 3.8 * next()
                } else {
                    cold.phi + 0.016 * (next() - 0.5)
                };
            }
            lanes.set(l, &el, &inflow);
            inputs.push((el, inflow));
        }
        let ix = &m.polar_index;
        let fast = solve_batch(&m.polars, ix, &rotor, &lanes);
        let portable = solve_batch_portable(&m.polars, ix, &rotor, &lanes);
        for (l, (el, inflow)) in inputs.iter().enumerate() {
            let one = solve_element(el, &m.polars, &rotor, inflow);
            assert_eq!(bits(&fast[l]), bits(&one), "lane {l}: {inflow:?}");
            assert_eq!(bits(&portable[l]), bits(&one), "lane {l}: {inflow:?}");
            cases += 1;
        }
    }
    assert_eq!(cases, 400 * LANES);
}

/// The polar bin index finds the binary search's cell for every angle: every row's own angle,
/// its f32 neighbours on either side, the midpoints between rows, angles beyond ±π (wrapped)
/// and random angles, in every polar of the NREL 5-MW; the interpolated rows are the same bits.
#[test]
fn polar_index_finds_the_binary_search_cell() {
    use gale::kernel::bem::{polar_row, polar_row_in};
    let m = gale::model::build(
        &gale::turbine::Turbine::nrel5mw(),
        &gale::model::StepSettings::default(),
    )
    .expect("model");
    let ix = &m.polar_index;
    eprintln!("{} bins per polar, at most {} steps", ix.bins(), ix.steps());
    assert!(ix.steps() <= 4, "{} steps", ix.steps());
    let mut polars: Vec<(u32, u32)> = m
        .elements
        .iter()
        .map(|e| (e.polar_start, e.polar_len))
        .collect();
    polars.dedup();
    let mut state = 0x1234_5678u32;
    let mut next = || {
        state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (state >> 8) as f32 / (1u32 << 24) as f32
    };
    let mut checked = 0;
    for &(start, len) in &polars {
        let rows = &m.polars[start as usize..(start + len) as usize];
        let mut angles = Vec::new();
        for (i, r) in rows.iter().enumerate() {
            let a = r.alpha;
            angles.extend([a, a.next_up(), a.next_down()]);
            if i + 1 < rows.len() {
                angles.push(0.5 * (a + rows[i + 1].alpha));
            }
        }
        angles.extend([-3.2, 3.2, 6.0, -6.0, f32::NAN]);
        angles.extend((0..2000).map(|_| -3.3 + 6.6 * next()));
        for a in angles {
            let want = polar_row(&m.polars, start, len, a);
            let got = polar_row_in(&m.polars, Some(ix), start, len, a);
            let bits = |r: &gale::kernel::types::PolarRow| {
                [r.alpha, r.cl, r.cd, r.cm, r.f_st, r.cl_fs, r.cl_inv].map(f32::to_bits)
            };
            assert_eq!(bits(&got), bits(&want), "polar at {start}, alpha {a}");
            checked += 1;
        }
    }
    assert!(checked > 10_000);
}
