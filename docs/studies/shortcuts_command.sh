#!/usr/bin/env bash
# Rebuild docs/studies/shortcuts.csv (+ .png/.pdf) from the committed analysis outputs of the
# shortcut runs (config/shortcuts_xie1*.yaml; docs/studies.md, § Shortcuts). Run from the repo root.
# Costs: both sides of a pair get the same stages, fluid + sediment (the rules' benchmark TSVs
# joined by '+', as docs/studies/shortcuts_60T_command.sh), so a saving is the pipeline's
# wherever the shortcut's cost lies; saving_{wall,cpu}_{fluid,sediment} give each stage's.
# Not timed: the 60 T analytic pair (docs/results/xie1_60T keeps no benchmark_fluid.tsv) and the
# seed pairs (noise, not shortcuts). The freeze pairs time the sediment stage only: their
# analytic-fluid runs (shortcut_runs/analytic_0p75L_4cm_*) keep no benchmark_fluid.tsv.
R=docs/studies/shortcut_runs
B=benchmark_sediment.tsv
F=benchmark_fluid.tsv
fs() { echo "$R/$1/$F+$R/$1/$B"; }      # fluid + sediment TSVs of one shortcut run
python -m benchmarks study_shortcuts --out docs/studies/shortcuts.csv \
 --pair "looped cycle vs SPH series (7 T)=$R/sph_series_0p5L,$R/sph_cycle_0p5L,$(fs sph_series_0p5L),$(fs sph_cycle_0p5L)" \
 --pair "looped cycle vs SPH series (7 T; velocity scaling)=$R/sph_series_0p5L_velocity,$R/sph_cycle_0p5L_velocity,$(fs sph_series_0p5L_velocity),$(fs sph_cycle_0p5L_velocity)" \
 --pair "DEM 0.5 L x 2.4 cm vs 0.75 L x 4 cm (7 T)=$R/sph_cycle_0p75L_4cm,$R/sph_cycle_0p5L,$(fs sph_cycle_0p75L_4cm),$(fs sph_cycle_0p5L)" \
 --pair "DEM 0.5 L x 2.4 cm vs 0.75 L x 4 cm (7 T; velocity scaling)=$R/sph_cycle_0p75L_4cm_velocity,$R/sph_cycle_0p5L_velocity,$(fs sph_cycle_0p75L_4cm_velocity),$(fs sph_cycle_0p5L_velocity)" \
 --pair "DEM 0.5 L vs 0.75 L at 2.4 cm (7 T)=$R/sph_cycle_0p75L,$R/sph_cycle_0p5L,$(fs sph_cycle_0p75L),$(fs sph_cycle_0p5L)" \
 --pair "analytic fluid vs SPH (7 T)=$R/sph_cycle_0p5L,$R/analytic_cycle_0p5L,$(fs sph_cycle_0p5L),$(fs analytic_cycle_0p5L)" \
 --pair "analytic fluid vs SPH (7 T; velocity scaling)=$R/sph_cycle_0p5L_velocity,$R/analytic_cycle_0p5L_velocity,$(fs sph_cycle_0p5L_velocity),$(fs analytic_cycle_0p5L_velocity)" \
 --pair "fluid 7 periods vs 15 (7 T)=$R/sph_cycle_0p5L,$R/spinup4_cycle_0p5L,$(fs sph_cycle_0p5L),$(fs spinup4_cycle_0p5L)" \
 --pair "fluid 7 periods vs 15 (7 T; velocity scaling)=$R/sph_cycle_0p5L_velocity,$R/spinup4_cycle_0p5L_velocity,$(fs sph_cycle_0p5L_velocity),$(fs spinup4_cycle_0p5L_velocity)" \
 --pair "analytic fluid vs SPH (60 T)=docs/results/xie1_60T_sph,docs/results/xie1_60T" \
 --pair "noise: bed seed 2 vs 1 (7 T)=$R/sph_cycle_0p5L,$R/sph_cycle_0p5L_seed2" \
 --pair "noise: bed seed 2 vs 1 (7 T; velocity scaling)=$R/sph_cycle_0p5L_velocity,$R/sph_cycle_0p5L_velocity_seed2" \
 --pair "freeze 4 D, rest 2 mm/s vs full (7 T; analytic, 0.75 L x 4 cm)=$R/analytic_0p75L_4cm_full,$R/analytic_0p75L_4cm_frozen,$R/analytic_0p75L_4cm_full/$B,$R/analytic_0p75L_4cm_frozen/$B" \
 --pair "freeze 6 D, rest 2 mm/s vs full (7 T; analytic, 0.75 L x 4 cm)=$R/analytic_0p75L_4cm_full,$R/analytic_0p75L_4cm_frozen6,$R/analytic_0p75L_4cm_full/$B,$R/analytic_0p75L_4cm_frozen6/$B" \
 --pair "freeze 4 D, rest 0.01 mm/s vs full (7 T; analytic, 0.75 L x 4 cm)=$R/analytic_0p75L_4cm_full,$R/analytic_0p75L_4cm_frozen_still,$R/analytic_0p75L_4cm_full/$B,$R/analytic_0p75L_4cm_frozen_still/$B" \
 --pair "freeze 4 D, rest 2 mm/s vs full (7 T; analytic, 0.75 L x 4 cm; velocity scaling)=$R/analytic_0p75L_4cm_full_velocity,$R/analytic_0p75L_4cm_frozen_velocity,$R/analytic_0p75L_4cm_full_velocity/$B,$R/analytic_0p75L_4cm_frozen_velocity/$B" \
 --pair "freeze 6 D, rest 2 mm/s vs full (7 T; analytic, 0.75 L x 4 cm; velocity scaling)=$R/analytic_0p75L_4cm_full_velocity,$R/analytic_0p75L_4cm_frozen6_velocity,$R/analytic_0p75L_4cm_full_velocity/$B,$R/analytic_0p75L_4cm_frozen6_velocity/$B"
