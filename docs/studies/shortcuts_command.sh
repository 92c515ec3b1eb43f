#!/usr/bin/env bash
# Rebuild docs/studies/shortcuts.csv (+ .png/.pdf) from the committed analysis outputs of the
# shortcut runs (config/shortcuts_xie1*.yaml; docs/studies.md, § Shortcuts). Run from the repo root.
R=docs/studies/shortcut_runs
B=benchmark_sediment.tsv
F=benchmark_fluid.tsv
python -m benchmarks study_shortcuts --out docs/studies/shortcuts.csv \
 --pair "looped cycle vs SPH series (7 T)=$R/sph_series_0p5L,$R/sph_cycle_0p5L,$R/sph_series_0p5L/$B,$R/sph_cycle_0p5L/$B" \
 --pair "looped cycle vs SPH series (7 T; velocity scaling)=$R/sph_series_0p5L_velocity,$R/sph_cycle_0p5L_velocity,$R/sph_series_0p5L_velocity/$B,$R/sph_cycle_0p5L_velocity/$B" \
 --pair "DEM 0.5 L x 2.4 cm vs 0.75 L x 4 cm (7 T)=$R/sph_cycle_0p75L_4cm,$R/sph_cycle_0p5L,$R/sph_cycle_0p75L_4cm/$B,$R/sph_cycle_0p5L/$B" \
 --pair "DEM 0.5 L x 2.4 cm vs 0.75 L x 4 cm (7 T; velocity scaling)=$R/sph_cycle_0p75L_4cm_velocity,$R/sph_cycle_0p5L_velocity,$R/sph_cycle_0p75L_4cm_velocity/$B,$R/sph_cycle_0p5L_velocity/$B" \
 --pair "DEM 0.5 L vs 0.75 L at 2.4 cm (7 T)=$R/sph_cycle_0p75L,$R/sph_cycle_0p5L,$R/sph_cycle_0p75L/$B,$R/sph_cycle_0p5L/$B" \
 --pair "analytic fluid vs SPH (7 T)=$R/sph_cycle_0p5L,$R/analytic_cycle_0p5L,$R/sph_cycle_0p5L/$F,$R/analytic_cycle_0p5L/$F" \
 --pair "analytic fluid vs SPH (7 T; velocity scaling)=$R/sph_cycle_0p5L_velocity,$R/analytic_cycle_0p5L_velocity,$R/sph_cycle_0p5L_velocity/$F,$R/analytic_cycle_0p5L_velocity/$F" \
 --pair "fluid 7 periods vs 15 (7 T)=$R/sph_cycle_0p5L,$R/spinup4_cycle_0p5L,$R/sph_cycle_0p5L/$F,$R/spinup4_cycle_0p5L/$F" \
 --pair "fluid 7 periods vs 15 (7 T; velocity scaling)=$R/sph_cycle_0p5L_velocity,$R/spinup4_cycle_0p5L_velocity,$R/sph_cycle_0p5L_velocity/$F,$R/spinup4_cycle_0p5L_velocity/$F" \
 --pair "analytic fluid vs SPH (60 T)=docs/results/xie1_60T_sph,docs/results/xie1_60T" \
 --pair "noise: bed seed 2 vs 1 (7 T)=$R/sph_cycle_0p5L,$R/sph_cycle_0p5L_seed2" \
 --pair "noise: bed seed 2 vs 1 (7 T; velocity scaling)=$R/sph_cycle_0p5L_velocity,$R/sph_cycle_0p5L_velocity_seed2" \
 --pair "freeze 4 D, rest 2 mm/s vs full (7 T; analytic, 0.75 L x 4 cm)=$R/analytic_0p75L_4cm_full,$R/analytic_0p75L_4cm_frozen,$R/analytic_0p75L_4cm_full/$B,$R/analytic_0p75L_4cm_frozen/$B" \
 --pair "freeze 6 D, rest 2 mm/s vs full (7 T; analytic, 0.75 L x 4 cm)=$R/analytic_0p75L_4cm_full,$R/analytic_0p75L_4cm_frozen6,$R/analytic_0p75L_4cm_full/$B,$R/analytic_0p75L_4cm_frozen6/$B" \
 --pair "freeze 4 D, rest 0.01 mm/s vs full (7 T; analytic, 0.75 L x 4 cm)=$R/analytic_0p75L_4cm_full,$R/analytic_0p75L_4cm_frozen_still,$R/analytic_0p75L_4cm_full/$B,$R/analytic_0p75L_4cm_frozen_still/$B" \
 --pair "freeze 4 D, rest 2 mm/s vs full (7 T; analytic, 0.75 L x 4 cm; velocity scaling)=$R/analytic_0p75L_4cm_full_velocity,$R/analytic_0p75L_4cm_frozen_velocity,$R/analytic_0p75L_4cm_full_velocity/$B,$R/analytic_0p75L_4cm_frozen_velocity/$B" \
 --pair "freeze 6 D, rest 2 mm/s vs full (7 T; analytic, 0.75 L x 4 cm; velocity scaling)=$R/analytic_0p75L_4cm_full_velocity,$R/analytic_0p75L_4cm_frozen6_velocity,$R/analytic_0p75L_4cm_full_velocity/$B,$R/analytic_0p75L_4cm_frozen6_velocity/$B"
