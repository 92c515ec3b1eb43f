# Issue 6: speed against accuracy and stability of both stages, as workflow targets.
#   snakemake studies --profile profiles/default --configfile config/studies.yaml
# writes results/studies/{sph_tradeoff,sph_stability,dem_tradeoff,dem_stability}.csv and their
# figures (PNG + PDF). Each SPH point is one job (results/studies/sph/<point>.json, with its
# benchmark: file), so the points run in parallel and a changed point reruns alone.
# Point definitions: benchmarks/study_sph.py (expand_points); DEM: benchmarks/study_dem.py.
cases: [xie1]
studies:
  threads: 1                 # numba threads per SPH point (points run side by side)
  sph:
    tradeoff:
      # Standing wave, Xie test 2 (the largest H, 7.5 cm: H/dp = 3 .. 10 at dp 2.5 .. 0.75 cm),
      # 9 periods, the last 3 scored against linear theory (W4 wall range, W5 node velocity).
      standing_wave:
        case: xie2
        periods: 9
        spinup: 6
        frames_per_period: 25
        base: {dp: 0.015, solver.cfl: 0.2, solver.integrator: verlet,
               physics.viscosity: laminar_sps, physics.density_diffusion: fourtakas}
        knobs:
          dp: [0.025, 0.015, 0.01, 0.0075]
          solver.cfl: [0.1, 0.2, 0.4]
          solver.integrator: [verlet, symplectic]
          physics.viscosity: [laminar_sps, artificial, laminar]
          physics.density_diffusion: [none, molteni, fourtakas]
      # The same standing wave around the flume's shipped default (config/flume/default.yaml:
      # symplectic at CFL 0.4, Laminar+SPS, Fourtakas; dp 0.015 as above), so that the default
      # itself is a point of a chart: its resolution, its CFL up to the stability map's 0.8.
      standing_wave_default:
        case: xie2
        periods: 9
        spinup: 6
        frames_per_period: 25
        base: {dp: 0.015, solver.cfl: 0.4, solver.integrator: symplectic,
               physics.viscosity: laminar_sps, physics.density_diffusion: fourtakas}
        knobs:
          dp: [0.025, 0.015, 0.01, 0.0075]
          solver.cfl: [0.2, 0.4, 0.6, 0.8]
          physics.viscosity: [laminar_sps, laminar]
          physics.density_diffusion: [fourtakas, molteni]
      # Martin & Moyce dam break (config/scenes/dambreak_validation.yaml), front error T <= 2.5.
      dambreak:
        particles_across: 20
        base: {solver.cfl: 0.2, solver.integrator: predictor_corrector,
               physics.viscosity: laminar_sps, physics.density_diffusion: none}
        knobs:
          particles_across: [10, 20, 40, 60]
          solver.cfl: [0.1, 0.2, 0.4]
          solver.integrator: [predictor_corrector, symplectic, verlet]
          physics.viscosity: [laminar_sps, artificial]
          physics.density_diffusion: [none, fourtakas]
    # Stability map: Xie test 1, coarse (dp 2 cm), 10 periods; every combination of the axes.
    stability:
      case: xie1
      periods: 10
      spinup: 7
      frames_per_period: 20
      base: {dp: 0.02, solver.integrator: verlet}
      axes:
        solver.cfl: [0.2, 0.4, 0.6, 0.8]
        physics.coefsound: [10, 20]
        physics.density_diffusion: [none, fourtakas]
        physics.viscosity: [laminar_sps, artificial]
      extra:
        # Verlet's leapfrog has half the stability interval of the two-evaluation schemes
        # (omega dt < 1 against < 2): the symplectic scheme at the CFLs where Verlet fails
        symplectic_cfl0.4_ddt: {solver.integrator: symplectic, solver.cfl: 0.4,
                                physics.coefsound: 10, physics.density_diffusion: fourtakas,
                                physics.viscosity: laminar_sps}
        symplectic_cfl0.6_ddt: {solver.integrator: symplectic, solver.cfl: 0.6,
                                physics.coefsound: 10, physics.density_diffusion: fourtakas,
                                physics.viscosity: laminar_sps}
        symplectic_cfl0.8_ddt: {solver.integrator: symplectic, solver.cfl: 0.8,
                                physics.coefsound: 10, physics.density_diffusion: fourtakas,
                                physics.viscosity: laminar_sps}
        symplectic_cfl0.4_noddt: {solver.integrator: symplectic, solver.cfl: 0.4,
                                  physics.coefsound: 10, physics.density_diffusion: none,
                                  physics.viscosity: laminar_sps}
        verlet_cfl0.25_ddt: {solver.cfl: 0.25, physics.coefsound: 10,
                             physics.density_diffusion: fourtakas, physics.viscosity: laminar_sps}
        verlet_cfl0.3_ddt: {solver.cfl: 0.3, physics.coefsound: 10,
                            physics.density_diffusion: fourtakas, physics.viscosity: laminar_sps}
        # the paper's set: cubic kernel, predictor-corrector, XSPH 0.5, Laminar+SPS, no diffusion
        paper_set: {physics.kernel: cubic, physics.coefh: 1.3, physics.xsph_eps: 0.5,
                    physics.viscosity: laminar_sps, physics.density_diffusion: none,
                    solver.integrator: predictor_corrector, solver.cfl: 0.2,
                    physics.coefsound: 10}
  dem:
    enabled: true
