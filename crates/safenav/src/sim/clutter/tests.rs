use std::collections::VecDeque;

use super::*;

/// An independent passability check: 4-connected moves between free cell centres whose whole
/// straight segment keeps `min_gap_m` from every blocked square and the edge, by the
/// library's exact segment clearance (not the centre-clearance shortcut the generator uses).
fn segment_chain_exists(f: &ClutterField, min_gap_m: f64) -> bool {
    let g = &f.grid;
    let cm = ClearanceMap::new(g);
    let mut seen = vec![false; g.len()];
    let mut queue = VecDeque::from([f.start_cell]);
    seen[g.index(f.start_cell)] = true;
    while let Some(c) = queue.pop_front() {
        if c == f.goal_cell {
            return true;
        }
        let a = g.world_from_cell(c);
        let (x, y) = (c.x as i64, c.y as i64);
        for (nx, ny) in [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)] {
            if !g.is_free_signed(nx, ny) {
                continue;
            }
            let n = Cell::new(nx as usize, ny as usize);
            let i = g.index(n);
            if !seen[i] && cm.segment_clearance_m(a, g.world_from_cell(n)) >= min_gap_m {
                seen[i] = true;
                queue.push_back(n);
            }
        }
    }
    false
}

#[test]
fn same_seed_same_field_and_seeds_differ() {
    let p = ClutterParams::default();
    let a = clutter_field(11, &p).unwrap();
    assert_eq!(a, clutter_field(11, &p).unwrap());
    let b = clutter_field(12, &p).unwrap();
    assert_ne!(a.grid, b.grid);
}

#[test]
fn fields_are_passable_for_the_disc_with_the_exact_segment_clearance() {
    let p = ClutterParams::default();
    for seed in 0..30 {
        let f = clutter_field(seed, &p).unwrap();
        assert!(
            segment_chain_exists(&f, p.robot_radius_m + p.safety_m),
            "seed {seed}: no chain keeping {} m",
            p.robot_radius_m + p.safety_m
        );
    }
}

#[test]
fn the_passability_check_rejects_real_fields() {
    // Dense clutter: some drawn fields are closed for the disc and must be redrawn; the
    // accepted ones are still passable. (If the check were vacuous nothing would be rejected.)
    let p = ClutterParams {
        density: 0.18,
        ..ClutterParams::default()
    };
    let mut rejected = 0;
    for seed in 0..10 {
        let f = clutter_field(seed, &p).unwrap();
        rejected += f.rejected_fields;
        assert!(
            segment_chain_exists(&f, p.robot_radius_m + p.safety_m),
            "seed {seed}"
        );
    }
    assert!(rejected > 0, "no field rejected at density 0.18");
}

#[test]
fn start_and_goal_are_clear_and_in_their_zones() {
    let p = ClutterParams::default();
    for seed in 0..30 {
        let f = clutter_field(seed, &p).unwrap();
        let cm = ClearanceMap::new(&f.grid);
        for (name, cell) in [("start", f.start_cell), ("goal", f.goal_cell)] {
            assert!(!f.grid.is_blocked(cell), "seed {seed}: {name} blocked");
            let c = cm.point_clearance_m(f.grid.world_from_cell(cell));
            assert!(
                c >= p.endpoint_clear_m - 1e-9,
                "seed {seed}: {name} clearance {c}"
            );
        }
        let (s, g) = (f.start.position(), f.goal);
        assert!(s.x <= p.zone_depth_m + 1e-9, "seed {seed}: start x {}", s.x);
        assert!(
            g.x >= f.grid.width_m() - p.zone_depth_m - 1e-9,
            "seed {seed}: goal x {}",
            g.x
        );
        assert_eq!(f.start.position(), f.grid.world_from_cell(f.start_cell));
        assert_eq!(f.goal, f.grid.world_from_cell(f.goal_cell));
    }
}

#[test]
fn density_and_size_are_as_asked() {
    for density in [0.0, 0.1, 0.2] {
        let p = ClutterParams {
            density,
            ..ClutterParams::default()
        };
        let f = clutter_field(3, &p).unwrap();
        assert_eq!((f.grid.width(), f.grid.height()), (80, 53));
        assert_eq!(f.obstacle_cells.len(), f.grid.count(CellState::Occupied));
        // Whole blocks overshoot the target by less than one block (9 cells of 4240).
        assert!(
            f.density >= density - 1e-3 && f.density <= density + 9.0 / 4240.0 + 1e-3,
            "asked {density}, got {}",
            f.density
        );
    }
}

#[test]
fn single_cell_blocks_hit_the_density_exactly() {
    // Single-cell blocks only: each accepted block adds at most one cell, so the count stops
    // exactly at the target.
    let p = ClutterParams {
        block_cells: (1, 1),
        density: 0.1,
        ..ClutterParams::default()
    };
    let f = clutter_field(5, &p).unwrap();
    assert_eq!(f.obstacle_cells.len(), (0.1f64 * 4240.0).round() as usize);
}

#[test]
fn empty_map_is_the_field_without_its_blocks() {
    let f = clutter_field(2, &ClutterParams::default()).unwrap();
    let m = f.empty_map();
    assert_eq!(m.count(CellState::Occupied), 0);
    assert_eq!((m.width(), m.height()), (f.grid.width(), f.grid.height()));
    assert_eq!(m.resolution_m(), f.grid.resolution_m());
    let back = crate::sim::world::with_unmapped_obstacles(&m, &f.obstacle_cells).unwrap();
    assert_eq!(back, f.grid);
}

#[test]
fn invalid_params_are_named() {
    let cases: [(&str, ClutterParams); 7] = [
        (
            "resolution_m",
            ClutterParams {
                resolution_m: f64::NAN,
                ..ClutterParams::default()
            },
        ),
        (
            "width_m",
            ClutterParams {
                width_m: 1e9,
                ..ClutterParams::default()
            },
        ),
        (
            "block_cells",
            ClutterParams {
                block_cells: (3, 2),
                ..ClutterParams::default()
            },
        ),
        (
            "density",
            ClutterParams {
                density: 0.9,
                ..ClutterParams::default()
            },
        ),
        (
            "endpoint_clear_m",
            ClutterParams {
                endpoint_clear_m: 0.1,
                ..ClutterParams::default()
            },
        ),
        (
            "zone_depth_m",
            ClutterParams {
                zone_depth_m: 7.0,
                ..ClutterParams::default()
            },
        ),
        (
            "max_attempts",
            ClutterParams {
                max_attempts: 0,
                ..ClutterParams::default()
            },
        ),
    ];
    for (name, p) in cases {
        let e = clutter_field(1, &p).unwrap_err().to_string();
        assert!(e.contains(&format!("`{name}`")), "{name}: {e}");
    }
}

#[test]
fn impassable_clutter_is_an_error_naming_the_density() {
    // Half the field in big blocks: the disc never gets through.
    let p = ClutterParams {
        density: 0.5,
        block_cells: (4, 8),
        max_attempts: 3,
        ..ClutterParams::default()
    };
    let e = clutter_field(1, &p).unwrap_err().to_string();
    assert!(e.contains("`density`"), "{e}");
}

mod properties {
    use proptest::prelude::*;

    use super::*;

    fn hostile_f64() -> impl Strategy<Value = f64> {
        prop_oneof![
            prop::sample::select(vec![
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                -1.0,
                0.0,
                1e-300,
                1e300,
                f64::MAX,
            ]),
            -1.0f64..20.0,
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Hostile parameters: an error naming the parameter, never a panic, and any
        /// field returned keeps its start and goal free.
        #[test]
        fn hostile_params_never_panic(
            width_m in hostile_f64(),
            height_m in hostile_f64(),
            resolution_m in hostile_f64(),
            density in hostile_f64(),
            zone_depth_m in hostile_f64(),
            endpoint_clear_m in hostile_f64(),
            robot_radius_m in hostile_f64(),
            safety_m in hostile_f64(),
            block_cells in (0usize..100, 0usize..100),
            max_attempts in prop::sample::select(vec![0usize, 1, 3, 20_000]),
            seed in any::<u64>(),
        ) {
            let p = ClutterParams {
                width_m,
                height_m,
                resolution_m,
                block_cells,
                density,
                zone_depth_m,
                endpoint_clear_m,
                robot_radius_m,
                safety_m,
                max_attempts,
            };
            match clutter_field(seed, &p) {
                Ok(f) => {
                    prop_assert!(!f.grid.is_blocked(f.start_cell));
                    prop_assert!(!f.grid.is_blocked(f.goal_cell));
                }
                Err(SimError::InvalidParameter { name, .. }) => prop_assert!(!name.is_empty()),
                Err(e) => prop_assert!(false, "unexpected error {}", e),
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        /// Any accepted field, whatever its parameters: passable for the disc by the exact
        /// segment clearance, endpoints clear, at least the asked density, reproducible.
        #[test]
        fn accepted_fields_keep_their_promises(
            seed in any::<u64>(),
            density in 0.0f64..0.18,
            lo in 1usize..=3,
            extra in 0usize..=2,
            radius in 0.1f64..0.25,
            resolution in prop::sample::select(vec![0.1, 0.15, 0.2]),
        ) {
            let p = ClutterParams {
                density,
                block_cells: (lo, lo + extra),
                robot_radius_m: radius,
                resolution_m: resolution,
                endpoint_clear_m: radius + 0.01 + resolution + 0.05,
                ..ClutterParams::default()
            };
            let f = match clutter_field(seed, &p) {
                Ok(f) => f,
                // Dense big blocks may find no passable field: an error naming the density,
                // never an unchecked field.
                Err(e) => {
                    prop_assert!(e.to_string().contains("`density`"), "{}", e);
                    return Ok(());
                }
            };
            prop_assert!(segment_chain_exists(&f, radius + p.safety_m));
            prop_assert!(f.density >= density - 0.5 / f.grid.len() as f64);
            let cm = ClearanceMap::new(&f.grid);
            for cell in [f.start_cell, f.goal_cell] {
                let c = cm.point_clearance_m(f.grid.world_from_cell(cell));
                prop_assert!(c >= p.endpoint_clear_m - 1e-9, "clearance {}", c);
            }
            prop_assert_eq!(&f, &clutter_field(seed, &p).unwrap());
        }
    }
}
