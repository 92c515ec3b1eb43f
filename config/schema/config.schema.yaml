$schema: "https://json-schema.org/draft/2020-12/schema"
title: breakwater-scour workflow configuration
description: >
  Top-level workflow keys. The stage sections (fluid.wcsph, fluid.analytic, sediment.config, analysis.options)
  are each validated by their own stage's schema at parse time, before any job runs.
type: object
additionalProperties: false
properties:
  cases_file:
    type: string
    default: config/cases.yaml
    description: YAML file with the named wave cases (T, H, h, D, rho_s, Zs_measured)
  cases:
    type: array
    items: {type: string}
    minItems: 1
    default: [xie1]
    description: names of the wave cases to run (keys of cases_file)
  case_overrides:
    type: object
    default: {}
    description: "per-case overrides merged over cases_file, e.g. {xie1: {H: 0.06}}; keys as in cases_file (the grain, D and rho_s, is sediment.config's and refused here)"
  codegen_cpu:
    type: ["null", string]
    enum: [null, x86-64-v2, x86-64-v3, x86-64-v4]
    default: null
    description: "the CPU target numba compiles the solver rules for: null = this host's CPU (its instruction set, FMA and AVX-512, can change a run's bits: fastmath contraction and reassociation in a chaotic flow and bed); an x86-64 level pins it (and switches numpy's SIMD dispatch above the level off), so every host that can run the level executes the same instructions (x86-64-v3 = AVX2 + FMA runs on AVX2 and AVX-512 hosts); refused before any job if this host lacks the level's features; recorded in every file (environment_json.codegen_cpu)"
  threads:
    type: object
    additionalProperties: false
    default: {}
    description: "numba threads per solver rule; bed and sediment run with exactly this count whatever --cores is (their results depend on it: the DEM sums in a thread-count-dependent order)"
    properties:
      fluid: {type: integer, minimum: 1, default: 2, description: numba threads of the fluid rule}
      bed: {type: integer, minimum: 1, default: 1, description: numba threads of the bed rule}
      sediment: {type: integer, minimum: 1, default: 2, description: numba threads of the DEM rule}
  fluid:
    type: object
    additionalProperties: false
    default: {}
    description: "the fluid stage: which source writes the field files, its section, and the near-bed streaming closure"
    properties:
      source:
        enum: [wcsph, analytic, file]
        default: wcsph
        description: "wcsph: the SPH flume (paper); analytic: linear standing wave + Longuet-Higgins streaming; file: existing field files (fluid.files)"
      files:
        type: object
        default: {}
        additionalProperties: {type: string}
        description: "source = file: {case: path of a fluid-field file}; each is checked (contract and case) before any job runs"
      wcsph:
        type: object
        default: {}
        description: "the flume section of the fluid stage (fluid_stage.flume.FLUME_SCHEMA; defaults = config/flume/default.yaml), used when source = wcsph"
      analytic:
        type: object
        default: {}
        description: "the analytic source's section (fluid_stage.analytic.ANALYTIC_SCHEMA), used when source = analytic"
      near_bed_streaming:
        type: object
        additionalProperties: false
        default: {}
        description: "near-bed streaming closure applied to the fluid file before it drives the sediment (fluid_stage/streaming_closure.py: the Longuet-Higgins drift of the unresolved Stokes layer, from the field's own oscillation); its own rule, so changing it reruns neither the fluid"
        properties:
          model: {enum: [none, longuet_higgins], default: none, description: "none: the field as the fluid source wrote it; longuet_higgins: the wall model"}
          band_dp: {type: number, exclusiveMinimum: 0, default: 2.0, description: "height [particle spacings dp] above the bed where the field's period mean is replaced"}
          taper_dp: {type: number, minimum: 0, default: 1.0, description: "cos^2 taper [dp] above the band"}
          reference_height: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.1, description: "height [fraction of h] of the oscillatory velocity that drives the closure"}
          smoothing_wavelengths: {type: number, minimum: 0, maximum: 0.25, default: 0.02, description: "Gaussian width [L] of the along-flume smoothing of that amplitude"}
          progressive_smoothing_wavelengths: {type: number, minimum: 0, maximum: 0.5, default: 0.25, description: "Gaussian width [L] of the further smoothing of the drift's progressive part, -(3/(4w)) |U|^2 dtheta/dx (the energy flux: no structure on the pattern's scale, but made from the SPH's noisy first-harmonic phase); 0: the closure before this key"}
          inner_profile: {enum: [auto, always], default: auto, description: "auto: the Stokes-layer shape of the drift only where the grid resolves the layer (else the bed row carries the edge streaming, as the field's oscillation there is not slowed); always: point-sampled on any grid (the closure before this key)"}
  sediment:
    type: object
    additionalProperties: false
    default: {}
    description: "the sediment stage: its config section (bed and run), the bed's extent and the record length in wave units, flux sections, and the named sets (variants on one fluid file)"
    properties:
      config:
        type: object
        default: {}
        description: the sediment stage's configuration (grain, contact, bed, fluid, output, health)
      bed_extent_wavelengths:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: if set, bed.x1 = this x L of the case (DEM only over the scouring region)
      bed_thickness:
        type: [object, "null"]
        additionalProperties: {type: number, exclusiveMinimum: 0}
        default: null
        description: "per-case bed.thickness [m], e.g. {xie4: 0.07}: those cases' beds get this depth of free grains (a set that gives bed.thickness itself keeps its own); the other cases keep sediment.config's. The analysis checks that a bed is at least the measured Zs,m + 5 D deep (bed_deep_enough_for_measured_Zs_m)"
      duration_periods:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: if set, the DEM simulated time fluid.duration = this x T of the case
      snapshots_per_period:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: if set, output.snapshot_interval = T / this (and diag_interval = T / (10 x this))
      sections_wavelengths:
        type: [array, "null"]
        items: {type: number, minimum: 0}
        default: null
        description: if set, flux sections at these multiples of L (e.g. [0.125, 0.25] for L/8 and L/4)
      sets:
        type: [object, "null"]
        default: null
        description: "named sediment variants, each a mapping of dotted keys of sediment.config to values (and optionally bed_extent_wavelengths or duration_periods, which then override sediment.bed_extent_wavelengths or sediment.duration_periods for that set, and extends: <set>, which continues that set's finished run to this set's longer duration_periods instead of starting over); null: one set 'base' (none when a sweep is given)"
  sweep:
    type: [object, "null"]
    default: null
    additionalProperties: false
    required: [key, values]
    description: "a sediment parameter sweep on one cached fluid file: one set per value, named <last key part>-<value>; null for none"
    properties:
      key: {type: string, description: "dotted key of sediment.config, e.g. fluid.lab_grain_diameter"}
      values: {type: array, minItems: 1, description: "one sediment set per value, all on the same fluid file"}
  analysis:
    type: object
    additionalProperties: false
    default: {}
    description: "the analysis stage: its options (validated at parse time) and the ParaView export"
    properties:
      options: {type: object, default: {}, description: analysis options (analysis/io.py OPTIONS_SCHEMA)}
      paraview: {type: boolean, default: true, description: export grains and fluid for ParaView}
  demo_dambreak:
    type: [number, "null"]
    exclusiveMinimum: 0
    default: null
    description: "particle spacing [m] of a Martin & Moyce dam break run as a demo of the fluid core (the validation scene, front vs the experiment: JSON + figure); null for none"
  scour_study:
    type: [object, "null"]
    default: null
    additionalProperties: false
    required: [case, points]
    description: >
      Sediment knobs scored against Xie's measured Zs,m (issue 6; target `scour_study`,
      benchmarks/study_scour.py): every point is a sediment set of this config run on `case`,
      all on the one fluid file; `base` is the set changes refer to; `pairs` compares shortcut
      sets with their full versions (benchmarks/study_shortcuts.py). Writes
      results/studies/scour_<case>.csv and, with pairs, results/studies/shortcuts_<case>.csv.
    properties:
      case: {type: string, description: "the case all points run on (one of cases)"}
      base: {type: [string, "null"], description: "set name the changes refer to (optional)"}
      points:
        type: object
        minProperties: 1
        description: "{set name: [knob, value label]}"
        additionalProperties: {type: array, minItems: 2, maxItems: 2, items: {type: string}}
      pairs:
        type: object
        description: "{label: [full-version set, shortcut set]} (optional)"
        additionalProperties: {type: array, minItems: 2, maxItems: 2, items: {type: string}}
  studies:
    type: object
    default: {}
    description: >
      Issue-6 studies (config/studies.yaml; target `studies`): `threads` per SPH point,
      `sph.tradeoff.<standing_wave|standing_wave_default|dambreak>` (case, periods, spinup, frames_per_period,
      base {dotted flume/scene key: value}, knobs {dotted key: [values]}), `sph.stability`
      (case, periods, spinup, base, axes {dotted key: [values]}, extra {label: settings}),
      `dem.enabled`. Point definitions: benchmarks/study_sph.py.
    additionalProperties: false
    properties:
      threads: {type: integer, minimum: 1, default: 1, description: numba threads per SPH point}
      sph:
        type: object
        additionalProperties: false
        description: "the SPH points (benchmarks/study_sph.py expand_points); each study's keys below"
        properties:
          tradeoff:
            type: object
            additionalProperties: false
            description: "one knob varied at a time around a base setting, per study"
            properties:
              standing_wave: &standing_wave_study
                type: object
                additionalProperties: false
                required: [knobs]
                description: "the flume's standing wave, scored against linear theory (W4, W5) over its stored periods"
                properties:
                  case: {type: string, default: xie1, description: "wave case"}
                  periods: {type: integer, minimum: 4, default: 9, description: "simulated periods"}
                  spinup: {type: integer, minimum: 3, description: "periods before the scored ones (default periods - 3; at least 3, the scoring's spin-up)"}
                  frames_per_period: {type: integer, minimum: 1, default: 25, description: "stored frames per period"}
                  base: {type: object, description: "{dotted flume key: value} every point starts from"}
                  knobs: {type: object, minProperties: 1, additionalProperties: {type: array, minItems: 1}, description: "{dotted flume key, or dp: [values]}"}
              standing_wave_default:
                <<: *standing_wave_study
                description: "the same standing wave around another base (config/studies.yaml: the flume's shipped default), its own chart and Pareto front"
              dambreak:
                type: object
                additionalProperties: false
                required: [knobs]
                description: "Martin & Moyce dam break (config/scenes/dambreak_validation.yaml), front error to T = 2.5"
                properties:
                  particles_across: {type: integer, minimum: 2, default: 20, description: "particles across the column in the base"}
                  base: {type: object, description: "{dotted scene key: value} every point starts from"}
                  knobs: {type: object, minProperties: 1, additionalProperties: {type: array, minItems: 1}, description: "{dotted scene key, or particles_across: [values]}"}
          stability:
            type: object
            additionalProperties: false
            required: [axes]
            description: "every combination of the axes (plus named extra points) on the flume"
            properties:
              case: {type: string, default: xie1, description: "wave case"}
              periods: {type: integer, minimum: 4, default: 9, description: "simulated periods"}
              spinup: {type: integer, minimum: 3, description: "periods before the scored ones (default periods - 3; at least 3)"}
              frames_per_period: {type: integer, minimum: 1, default: 25, description: "stored frames per period"}
              base: {type: object, description: "{dotted flume key: value} every point starts from"}
              axes: {type: object, minProperties: 1, additionalProperties: {type: array, minItems: 1}, description: "{dotted flume key: [values]}"}
              extra: {type: object, additionalProperties: {type: object}, description: "{label: {dotted flume key: value}}"}
      dem:
        type: object
        additionalProperties: false
        default: {}
        description: "the DEM speed-accuracy and stability studies (one job)"
        properties:
          enabled: {type: boolean, default: false, description: "run the DEM speed-accuracy and stability studies (benchmarks/study_dem.py)"}
