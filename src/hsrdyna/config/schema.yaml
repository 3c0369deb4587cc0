# JSON Schema (draft 2020-12, written in YAML) of an hsrdyna configuration.
# One source of truth: the package validates against it, the Snakefile validates against it
# (config/schema.yaml is a link to this file), and load_config(None) takes its defaults.
# Units are SI unless the key name says otherwise (speed_kmh, wavelengths_m, amplitudes_mm).
$schema: "https://json-schema.org/draft/2020-12/schema"
title: hsrdyna configuration
description: >-
  Parameters of the vertical train-track interaction model (docs/model.md), its solver and the
  parametric study. Vehicle values are the published full-vehicle values; the model halves them.
type: object
additionalProperties: false
properties:
  vehicle:
    description: Full-vehicle parameters of one passenger car (the half model uses half of each).
    type: object
    additionalProperties: false
    default: {}
    properties:
      car_body_mass:
        description: Car body mass, full vehicle [kg].
        type: number
        exclusiveMinimum: 0
        default: 24000.0
      car_body_pitch_inertia:
        description: Car body pitch moment of inertia, full vehicle [kg m^2].
        type: number
        exclusiveMinimum: 0
        default: 1.34e+6
      bogie_mass:
        description: Mass of one bogie frame, full vehicle [kg].
        type: number
        exclusiveMinimum: 0
        default: 3040.0
      bogie_pitch_inertia:
        description: Pitch moment of inertia of one bogie, full vehicle [kg m^2].
        type: number
        exclusiveMinimum: 0
        default: 3930.0
      wheelset_mass:
        description: Mass of one wheelset, full vehicle [kg].
        type: number
        exclusiveMinimum: 0
        default: 2003.0
      primary_stiffness:
        description: Primary suspension stiffness per wheelset, full vehicle [N/m].
        type: number
        exclusiveMinimum: 0
        default: 1.4e+6
      primary_damping:
        description: Primary suspension damping per wheelset, full vehicle [N s/m].
        type: number
        minimum: 0
        default: 1.2e+5
      secondary_stiffness:
        description: Secondary suspension stiffness per bogie, full vehicle [N/m].
        type: number
        exclusiveMinimum: 0
        default: 4.5e+5
      secondary_damping:
        description: Secondary suspension damping per bogie, full vehicle [N s/m].
        type: number
        minimum: 0
        default: 4.0e+4
      bogie_half_distance:
        description: Half the distance between the bogie centres, Lc [m].
        type: number
        exclusiveMinimum: 0
        default: 9.35
      wheelbase_half:
        description: Half the bogie wheelbase, Lt [m] (must be smaller than Lc).
        type: number
        exclusiveMinimum: 0
        default: 1.5
      wheel_radius:
        description: Wheel rolling radius [m] (used by Zhai's Hertz constant).
        type: number
        exclusiveMinimum: 0
        default: 0.46
  track:
    description: Rail, foundation and finite-element mesh.
    type: object
    additionalProperties: false
    default: {}
    properties:
      rail:
        description: The rail (one rail), UIC60 by default.
        type: object
        additionalProperties: false
        default: {}
        properties:
          youngs_modulus:
            description: Young's modulus of the rail steel [Pa].
            type: number
            exclusiveMinimum: 0
            default: 2.1e+11
          second_moment_of_area:
            description: Second moment of area of the rail section [m^4] (UIC60).
            type: number
            exclusiveMinimum: 0
            default: 3.055e-5
          mass_per_length:
            description: Rail mass per unit length [kg/m] (UIC60).
            type: number
            exclusiveMinimum: 0
            default: 60.34
          beam:
            description: >-
              Beam theory of the rail: euler_bernoulli (Hermite cubic elements, the default)
              or timoshenko (shear deformation and rotary inertia, interdependent
              interpolation elements; docs/timoshenko.md).
            enum: [euler_bernoulli, timoshenko]
            default: euler_bernoulli
          shear_modulus:
            description: Shear modulus G of the rail steel [Pa] (Timoshenko rail only).
            type: number
            exclusiveMinimum: 0
            default: 8.1e+10
          shear_coefficient:
            description: >-
              Timoshenko shear coefficient kappa of the rail section [1] (Timoshenko rail
              only; 0.4 for UIC60).
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.4
          area:
            description: >-
              Cross-section area A of the rail [m^2] (Timoshenko rail only: shear stiffness
              kappa G A and rotary inertia m I / A; UIC60 = 60.34 kg/m / 7850 kg/m^3).
            type: number
            exclusiveMinimum: 0
            default: 7.687e-3
      foundation:
        description: Continuous Kelvin foundation under one rail.
        type: object
        additionalProperties: false
        default: {}
        properties:
          stiffness:
            description: Foundation stiffness per unit length of rail, k [N/m^2].
            type: number
            exclusiveMinimum: 0
            default: 6.0e+7
          damping:
            description: Foundation viscous damping per unit length of rail, c [N s/m^2].
            type: number
            minimum: 0
            default: 6.0e+4
      mesh:
        description: Finite-element mesh of the rail.
        type: object
        additionalProperties: false
        default: {}
        properties:
          window_length:
            description: >-
              Length of the computational window that travels with the train (mode window),
              centred on the car body [m]. Must exceed the vehicle length plus two end margins.
            type: number
            exclusiveMinimum: 0
            default: 60.0
          fine_element_size:
            description: >-
              Element length in the refined zone around the wheels [m] (0.25 m from the
              convergence study in docs/verification.md; the paper used 0.5 m).
            type: number
            exclusiveMinimum: 0
            default: 0.25
          coarse_element_size:
            description: >-
              Element length towards the window ends [m]; a whole multiple of
              fine_element_size.
            type: number
            exclusiveMinimum: 0
            default: 1.0
          fine_zone_margin:
            description: >-
              Distance the refined zone extends beyond the outer wheels, behind and ahead of
              the train, in mode window [m]. 16 m from the window study in
              docs/verification.md (halving it changes no DAF by more than 0.2 %):
              re-injection then interpolates only where the rail barely moves.
            type: number
            minimum: 0
            default: 16.0
          end_margin:
            description: >-
              Minimum distance between any wheel and a mesh end over the whole run, mode fixed
              [m]; in mode window the ends stay window_length/2 - (Lc + Lt) from the outer
              wheels, which must be at least this much.
            type: number
            exclusiveMinimum: 0
            default: 15.0
      support:
        description: >-
          How the rail is supported: continuous (a Kelvin foundation, track.foundation) or
          discrete (rail pads, sleepers, ballast and subgrade at every sleeper,
          track.sleepers).
        type: string
        enum: [continuous, discrete]
        default: continuous
      sleepers:
        description: >-
          Discrete supports per rail seat, in series pad - sleeper - ballast - ballast mass -
          subgrade - ground (defaults: Zhai, Wang and Lin 2004); used when track.support is
          discrete.
        type: object
        additionalProperties: false
        default: {}
        properties:
          spacing:
            description: Sleeper spacing s [m]; on discrete track a whole multiple of track.mesh.fine_element_size.
            type: number
            exclusiveMinimum: 0
            default: 0.6
          first:
            description: Position of one sleeper, x_first [m]; sleepers sit at x_first + j s for every integer j.
            type: number
            default: 0.3
          pad_stiffness:
            description: Rail pad stiffness per rail seat, k_p [N/m].
            type: number
            minimum: 0
            default: 6.5e+7
          pad_damping:
            description: Rail pad damping per rail seat, c_p [N s/m].
            type: number
            minimum: 0
            default: 7.5e+4
          sleeper_mass:
            description: Sleeper mass per rail seat (half a sleeper), M_s [kg].
            type: number
            minimum: 0
            default: 125.5
          ballast_stiffness:
            description: Ballast stiffness per rail seat, k_b [N/m].
            type: number
            minimum: 0
            default: 1.3775e+8
          ballast_damping:
            description: Ballast damping per rail seat, c_b [N s/m].
            type: number
            minimum: 0
            default: 5.88e+4
          ballast_mass:
            description: Vibrating ballast mass per rail seat, M_b [kg].
            type: number
            minimum: 0
            default: 531.4
          subgrade_stiffness:
            description: Subgrade stiffness per rail seat, k_f [N/m].
            type: number
            minimum: 0
            default: 7.75e+7
          subgrade_damping:
            description: Subgrade damping per rail seat, c_f [N s/m].
            type: number
            minimum: 0
            default: 3.115e+4
          ballast_shear_stiffness:
            description: Shear stiffness between neighbouring ballast masses, k_w [N/m].
            type: number
            minimum: 0
            default: 0.0
          ballast_shear_damping:
            description: Shear damping between neighbouring ballast masses, c_w [N s/m].
            type: number
            minimum: 0
            default: 0.0
      sections:
        description: >-
          Stretches [start, end) of track [m] that override foundation (continuous track) or
          sleeper (discrete track) values, in order along the track and not overlapping; a
          sleeper belongs to the section containing its position, an element (continuous
          track) to the section containing its midpoint.
        type: array
        default: []
        items:
          type: object
          additionalProperties: false
          required: [start, end]
          properties:
            start:
              description: Start of the stretch [m].
              type: number
            end:
              description: End of the stretch [m] (excluded).
              type: number
            foundation:
              description: Foundation values of the stretch (continuous track).
              type: object
              additionalProperties: false
              properties:
                stiffness:
                  description: Foundation stiffness per unit length of rail, k [N/m^2].
                  type: number
                  exclusiveMinimum: 0
                damping:
                  description: Foundation damping per unit length of rail, c [N s/m^2].
                  type: number
                  minimum: 0
            sleepers:
              description: Sleeper and support values of the stretch (discrete track).
              type: object
              additionalProperties: false
              properties:
                spacing:
                  description: Sleeper spacing s [m]; on discrete track a whole multiple of track.mesh.fine_element_size.
                  type: number
                  exclusiveMinimum: 0
                first:
                  description: Position of one sleeper, x_first [m]; sleepers sit at x_first + j s for every integer j.
                  type: number
                pad_stiffness:
                  description: Rail pad stiffness per rail seat, k_p [N/m].
                  type: number
                  minimum: 0
                pad_damping:
                  description: Rail pad damping per rail seat, c_p [N s/m].
                  type: number
                  minimum: 0
                sleeper_mass:
                  description: Sleeper mass per rail seat (half a sleeper), M_s [kg].
                  type: number
                  minimum: 0
                ballast_stiffness:
                  description: Ballast stiffness per rail seat, k_b [N/m].
                  type: number
                  minimum: 0
                ballast_damping:
                  description: Ballast damping per rail seat, c_b [N s/m].
                  type: number
                  minimum: 0
                ballast_mass:
                  description: Vibrating ballast mass per rail seat, M_b [kg].
                  type: number
                  minimum: 0
                subgrade_stiffness:
                  description: Subgrade stiffness per rail seat, k_f [N/m].
                  type: number
                  minimum: 0
                subgrade_damping:
                  description: Subgrade damping per rail seat, c_f [N s/m].
                  type: number
                  minimum: 0
                ballast_shear_stiffness:
                  description: Shear stiffness between neighbouring ballast masses, k_w [N/m].
                  type: number
                  minimum: 0
                ballast_shear_damping:
                  description: Shear damping between neighbouring ballast masses, c_w [N s/m].
                  type: number
                  minimum: 0
  contact:
    description: Non-linear Hertz wheel-rail contact.
    type: object
    additionalProperties: false
    default: {}
    properties:
      hertz_constant:
        description: >-
          Hertz constant K_H [N/m^1.5]; null takes Zhai's formula
          K_H = (4.57e-8 R^-0.149)^-1.5 from the wheel radius.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
  irregularity:
    description: >-
      Vertical rail profile (positive upward): one base profile (kind) plus local defects;
      wheel flats are felt by their own wheel (docs/irregularity.md, docs/model.md section 4).
    type: object
    additionalProperties: false
    default: {}
    properties:
      kind:
        description: >-
          Base profile. sinusoidal - the paper's rough zone (rough_start, rough_length and the
          case's wavelength_m, amplitude_mm); random - a random profile from a track spectrum
          (irregularity.random); profile - a measured profile from a CSV file
          (irregularity.profile.file); none - a perfect rail (defects and flats only).
        type: string
        enum: [sinusoidal, random, profile, none]
        default: sinusoidal
      rough_start:
        description: Track position where the rough zone starts, x_r0 [m].
        type: number
        default: 20.0
      rough_length:
        description: Length of the rough zone, L_r [m].
        type: number
        exclusiveMinimum: 0
        default: 25.0
      end_at_zero_crossing:
        description: >-
          End the rough zone at the last zero of the sine within rough_length (a whole number
          of half wavelengths), so that the profile has no step where it ends. false applies
          paper eq. 10 (docs/model.md §4) literally: with L_r / lambda not a multiple of 1/2 (25 m and
          lambda = 1.5 m) the rail then ends the zone with a step of a |sin(2 pi L_r/lambda)|
          (0.43 mm for a = 0.5 mm) whose impact dominates the DAF.
        type: boolean
        default: true
      random:
        description: >-
          Random profile (kind random): the sum of harmonics of a one-sided vertical-profile
          PSD G(Omega) [m^2/(rad/m)], Omega = 2 pi / lambda [rad/m], variance = integral of
          G dOmega over the band; phases from numpy.random.default_rng(seed), so a seed names
          one track (docs/irregularity.md).
        type: object
        additionalProperties: false
        default: {}
        properties:
          spectrum:
            description: >-
              Track spectrum. german - the German high-speed spectrum (uses level); fra - the
              FRA classes of conventional-speed track, far rougher than a high-speed line
              (uses track_class).
            type: string
            enum: [german, fra]
            default: german
          level:
            description: German spectrum - low or high interference (ignored for fra).
            type: string
            enum: [low, high]
            default: low
          track_class:
            description: FRA track class, 1 (worst) to 6 (best); null for german.
            type: [integer, "null"]
            minimum: 1
            maximum: 6
            default: null
          wavelength_min:
            description: >-
              Shortest generated wavelength lambda_min [m]; at least 4 fine rail elements
              (4 x track.mesh.fine_element_size, 1 m with the default mesh).
            type: number
            exclusiveMinimum: 0
            default: 1.0
          wavelength_max:
            description: Longest generated wavelength lambda_max [m], > wavelength_min.
            type: number
            exclusiveMinimum: 0
            default: 50.0
          harmonics:
            description: Number of harmonics N at the midpoints of the band [1].
            type: integer
            minimum: 1
            default: 2000
          seed:
            description: >-
              Seed of numpy.random.default_rng for the phases (a non-negative integer); the
              same seed gives the same track.
            type: integer
            minimum: 0
            default: 0
          start:
            description: Track position where the random zone starts, x_s [m].
            type: number
            default: 20.0
          length:
            description: Length of the random zone, L [m].
            type: number
            exclusiveMinimum: 0
            default: 100.0
          taper:
            description: >-
              Raised-cosine taper at each end of the zone, T [m] (0 <= 2 T <= length).
            type: number
            minimum: 0
            default: 5.0
      profile:
        description: Measured profile (kind profile).
        type: object
        additionalProperties: false
        default: {}
        properties:
          file:
            description: >-
              CSV file with the header x_m,eta_m: track position [m] (strictly increasing)
              and profile [m] (positive upward), linearly interpolated, zero outside; its
              SHA-256 is stored in the case file. A relative path is relative to the working
              directory.
            type: [string, "null"]
            default: null
      defects:
        description: >-
          Local defects added to the base profile, each a mapping by kind:
          {kind: dipped_joint, position [m], half_angle [rad], half_length [m]} - a V-shaped
          dip of depth half_angle x half_length; {kind: dip, position [m], depth [m],
          length [m]} - a cosine dip (hanging sleeper, weld, settlement). Each must lie ahead
          of the leading wheel at t = 0.
        type: array
        default: []
        items:
          type: object
          required: [kind]
          properties:
            kind:
              description: dipped_joint or dip.
              type: string
              enum: [dipped_joint, dip]
            position:
              description: Centre of the defect along the track, x0 [m].
              type: number
            half_angle:
              description: dipped_joint - half angle alpha of the V [rad], > 0.
              type: number
              exclusiveMinimum: 0
            half_length:
              description: dipped_joint - half length b of the V [m], > 0.
              type: number
              exclusiveMinimum: 0
            depth:
              description: dip - depth d at the centre [m], > 0.
              type: number
              exclusiveMinimum: 0
            length:
              description: dip - length L [m], > 0.
              type: number
              exclusiveMinimum: 0
          allOf:
            - if:
                required: [kind]
                properties:
                  kind:
                    const: dipped_joint
              then:
                required: [position, half_angle, half_length]
                additionalProperties: false
                properties:
                  kind: true
                  position: true
                  half_angle: true
                  half_length: true
            - if:
                required: [kind]
                properties:
                  kind:
                    const: dip
              then:
                required: [position, depth, length]
                additionalProperties: false
                properties:
                  kind: true
                  position: true
                  depth: true
                  length: true
      wheel_flats:
        description: >-
          Wheel flats, each {wheel, length [m], first_contact [m]}: a rounded flat of depth
          length^2 / (16 vehicle.wheel_radius) on that wheel, first touching the rail when
          the wheel is at first_contact, then once every turn (2 pi R).
        type: array
        default: []
        items:
          type: object
          additionalProperties: false
          required: [wheel, length, first_contact]
          properties:
            wheel:
              description: Wheel number, 1 (leading) to the number of wheels.
              type: integer
              minimum: 1
            length:
              description: Flat length L_f [m], > 0 and shorter than the circumference.
              type: number
              exclusiveMinimum: 0
            first_contact:
              description: Wheel position where the flat first touches the rail, x_f [m].
              type: number
  scenario:
    description: The run.
    type: object
    additionalProperties: false
    default: {}
    properties:
      run_out:
        description: >-
          The run ends when the trailing wheel is this far past the last excitation (the
          rough or random zone, a measured profile, the last defect) [m]; a wheel flat
          alone runs until its wheel has turned 4 times past first_contact.
        type: number
        minimum: 0
        default: 5.0
      gravity:
        description: Gravitational acceleration [m/s^2].
        type: number
        exclusiveMinimum: 0
        default: 9.81
  solver:
    description: Time integration.
    type: object
    additionalProperties: false
    default: {}
    properties:
      time_step:
        description: Newmark time step dt [s].
        type: number
        exclusiveMinimum: 0
        default: 5.0e-5
      newmark_alpha:
        description: Newmark alpha (beta in most texts); 1/4 is the average acceleration rule.
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.25
      newmark_delta:
        description: Newmark delta (gamma in most texts); 1/2 adds no numerical damping.
        type: number
        minimum: 0.5
        maximum: 1.0
        default: 0.5
      tolerance:
        description: >-
          Newton-Raphson tolerance on the contact forces, relative to the static wheel
          load P0 [1].
        type: number
        exclusiveMinimum: 0
        maximum: 0.01
        default: 1.0e-10
      max_iterations:
        description: Newton-Raphson iterations allowed per time step before the run fails.
        type: integer
        minimum: 1
        default: 50
      mode:
        description: >-
          window - a short mesh that follows the train, re-injected by Hermite interpolation;
          fixed - one long mesh of fine elements covering the whole run (for verification).
        type: string
        enum: [window, fixed]
        default: window
      reinjection_interval:
        description: >-
          Distance the train travels between two re-injections of the rail state onto the
          shifted window [m]; a whole multiple of fine_element_size (a multiple of
          coarse_element_size also maps every coarse node onto an old node).
        type: number
        exclusiveMinimum: 0
        default: 1.0
      allow_unresolved:
        description: >-
          Run a case even when it breaks a resolution limit of docs/limits.md (too few time
          steps per period, too few fine elements per wavelength, too little mesh clearance
          around the wheels or too short a fine zone). false refuses such a case naming the
          key and the limit; true runs it, prints a warning and stores it in the case file's
          `warnings` attribute. Not needed for the default study.
        type: boolean
        default: false
      max_steps:
        description: >-
          Largest number of time steps a run may take [1]; a case that needs more (steps =
          ceil(distance / speed / time_step), distance = rough zone end + run_out + the
          train length) is refused before it starts. The default study needs at most 43 812
          (100 km/h); 5e6 steps take 1 to 4 min on a 2-core development machine (10 to 50
          microseconds a step). Raise it for longer runs.
        type: integer
        minimum: 1
        default: 5000000
      max_dof_steps:
        description: >-
          Largest work of a run, rail degrees of freedom x time steps [1]: each step costs
          about 20 to 70 ns per rail DOF here, so the default 1e10 is a few minutes. It binds
          in mode fixed, whose mesh covers the whole run (a 10 km rough zone would take hours);
          a default study case needs at most 2e7. Raise it for longer runs.
        type: number
        exclusiveMinimum: 0
        default: 1.0e+10
  output:
    description: What each case stores.
    type: object
    additionalProperties: false
    default: {}
    properties:
      sample_interval:
        description: >-
          Interval between stored samples of the time histories [s] (rounded to a whole number
          of time steps); null stores every step. DAF and force extremes always use every
          step. 2.5e-4 s samples at 4 kHz, well above the contact dynamics, and keeps a study
          case at 0.6 MB.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: 2.5e-4
      snapshot_times:
        description: Times at which the rail deflection along x is stored [s].
        type: array
        items:
          type: number
          minimum: 0
        default: [0.55]
      snapshot_spacing:
        description: Spacing of the points of a rail snapshot [m].
        type: number
        exclusiveMinimum: 0
        default: 0.1
      max_memory_mb:
        description: >-
          Largest estimated memory of one run [MiB]: stored time histories, rail snapshots
          and the rail's matrices and state (formula in docs/limits.md). A case above it is
          refused before any memory is allocated, naming the key that makes it large.
          A default study case needs at most 1.3 MiB.
        type: number
        exclusiveMinimum: 0
        default: 1024.0
      observation_points:
        description: >-
          Positions x fixed on the track [m] where the rail displacement and acceleration
          and the force into the ground are recorded (ground_force: the foundation force
          over one sleeper bay of 0.6 m centred on the point, continuous track). Each must
          lie inside the run (from track.mesh.end_margin behind the trailing wheel at t = 0
          to as far ahead of the leading wheel at the end) and appear once; zero while the computational window does not cover it.
        type: array
        items:
          type: number
        default: []
      variables:
        description: >-
          The time histories a case file stores (null: all of them, as before); the DAF,
          the static load, the force extremes and the contact loss of every wheel are always
          kept. E.g. [] for a large study that reads only its DAF table, or [contact_force].
        type: [array, "null"]
        items:
          type: string
          enum:
            - contact_force
            - wheel_displacement
            - rail_displacement_at_wheel
            - irregularity_at_wheel
            - rail_deflection_snapshot
            - car_body_acceleration
            - bogie_acceleration
            - rail_displacement_at_point
            - rail_acceleration_at_point
            - ground_force
        uniqueItems: true
        default: null
  soil:
    description: >-
      The ground under the track (docs/soil.md): horizontally layered viscoelastic soil on a
      half-space, with hysteretic damping. Used by the receivers (ground.receivers) and by
      the critical speed (hsrdyna critical-speed); a case without receivers ignores it.
    type: object
    additionalProperties: false
    default: {}
    properties:
      layers:
        description: >-
          The layers, top first; the last entry has thickness null and is the underlying
          half-space. Each layer's Poisson's ratio (C_p^2 - 2 C_s^2) / (2 (C_p^2 - C_s^2))
          must lie in [0, 0.5), that is C_p >= sqrt(2) C_s.
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [thickness, shear_wave_speed, compression_wave_speed, density,
                     damping_ratio]
          properties:
            thickness:
              description: Layer thickness [m]; null for the half-space (last entry only).
              type: [number, "null"]
              exclusiveMinimum: 0
            shear_wave_speed:
              description: Shear wave speed C_s [m/s].
              type: number
              exclusiveMinimum: 0
            compression_wave_speed:
              description: Compression wave speed C_p [m/s].
              type: number
              exclusiveMinimum: 0
            density:
              description: Mass density [kg/m^3].
              type: number
              exclusiveMinimum: 0
            damping_ratio:
              description: >-
                Hysteretic damping ratio beta [1] (moduli times 1 + 2 i beta); at least
                0.001, which the wavenumber integration of the soil's response needs.
              type: number
              minimum: 0.001
              exclusiveMaximum: 0.5
        default:
          - {thickness: null, shear_wave_speed: 250.0, compression_wave_speed: 500.0,
             density: 1900.0, damping_ratio: 0.03}
      track_width:
        description: >-
          Width b of the strip through which the track loads the soil [m] (critical speed).
        type: number
        exclusiveMinimum: 0
        default: 3.0
      track_mass_per_length:
        description: >-
          Mass of the track above the soil per unit length, both rails [kg/m] (sleepers and
          ballast smeared: (2 x 125.5 + 2 x 531.4) / 0.6; critical speed).
        type: number
        minimum: 0
        default: 2190.3
  ground:
    description: >-
      Ground-borne vibration at receivers beside the line (docs/ground_vibration.md): the
      forces into the ground, carried through the soil (one-way coupling).
    type: object
    additionalProperties: false
    default: {}
    properties:
      receivers:
        description: >-
          Surface points {x, y} [m] (x along the track, y >= 0 the distance from the
          centreline) where the ground velocity is computed; none: no soil computation. A
          receiver needs y >= 1 m and sources over max(40 m, 2 y) on either side of x, and
          the forces sampled at least every 4 ms (output.sample_interval); refused otherwise
          (docs/ground_vibration.md).
        type: array
        items:
          type: object
          additionalProperties: false
          required: [x, y]
          properties:
            x:
              type: number
            y:
              type: number
              minimum: 0
        default: []
      source_zone:
        description: >-
          The stretch {start, end} [m] whose sleepers (discrete track) or 0.6 m bays
          (continuous track, centred at 0.3 + 0.6 j) act as sources; null: every one the train
          reaches after t = 0 and leaves before the end, from track.mesh.end_margin ahead of
          the leading wheel at t = 0 to track.mesh.end_margin behind the trailing wheel at
          the end.
        type: [object, "null"]
        additionalProperties: false
        required: [start, end]
        properties:
          start:
            type: number
          end:
            type: number
        default: null
      max_speed_ratio:
        description: >-
          Receivers are refused when the speed reaches this fraction of the soil's lowest
          wave speed c_min (the one-way model's limit), unless solver.allow_unresolved.
          The default 0.4 replaced 0.5: at 0.4 the one-way model misses at most 3.9 % of the
          track's dynamic amplification on every soil tried, at 0.5 up to 6.3 %
          (docs/critical_speed.md).
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.4
      criterion_vdb:
        description: >-
          Vibration criterion [VdB re 1 micro-inch/s] against which each receiver's level
          is judged (72: FTA, residences, frequent events).
        type: number
        default: 72.0
  train:
    description: >-
      The train: identical cars (or per-car vehicle overrides) whose centres are car_length
      apart; car 1 leads with its centre at x = 0 at t = 0. Cars are not coupled vertically.
    type: object
    additionalProperties: false
    default: {}
    properties:
      cars:
        description: Number of cars [1], a whole number >= 1.
        type: integer
        minimum: 1
        default: 1
      car_length:
        description: >-
          Distance between the centres of neighbouring cars [m]; with more than one car at
          least the car's wheelbase span 2 (Lc + Lt).
        type: number
        exclusiveMinimum: 0
        default: 25.0
      vehicles:
        description: >-
          Per-car vehicle data, front to back: empty (every car is the vehicle section) or
          one mapping per car of vehicle keys that override the vehicle section for that car
          (e.g. heavier power cars at the ends).
        type: array
        items:
          type: object
          additionalProperties: false
          properties:
            car_body_mass: {type: number, exclusiveMinimum: 0}
            car_body_pitch_inertia: {type: number, exclusiveMinimum: 0}
            bogie_mass: {type: number, exclusiveMinimum: 0}
            bogie_pitch_inertia: {type: number, exclusiveMinimum: 0}
            wheelset_mass: {type: number, exclusiveMinimum: 0}
            primary_stiffness: {type: number, exclusiveMinimum: 0}
            primary_damping: {type: number, minimum: 0}
            secondary_stiffness: {type: number, exclusiveMinimum: 0}
            secondary_damping: {type: number, minimum: 0}
            bogie_half_distance: {type: number, exclusiveMinimum: 0}
            wheelbase_half: {type: number, exclusiveMinimum: 0}
            wheel_radius: {type: number, exclusiveMinimum: 0}
        default: []
      window_length:
        description: >-
          Length of the computational window of the whole train in mode window [m]; null
          takes track.mesh.window_length + (cars - 1) car_length (the single car's margins at
          both ends). Set by hand, it must cover the train with track.mesh.end_margin and one
          solver.reinjection_interval at each end.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
  study:
    description: The parametric grid (speed x wavelength x amplitude) and how it is run.
    type: object
    additionalProperties: false
    default: {}
    properties:
      speeds_kmh:
        description: Train speeds [km/h].
        type: array
        minItems: 1
        items:
          type: number
          exclusiveMinimum: 0
        default: [100, 110, 120, 130, 140, 150, 160, 170, 180, 190, 200, 210, 220, 230, 240, 250,
                  260, 270, 280, 290, 300, 310, 320, 330, 340, 350, 360, 370, 380, 390, 400]
      wavelengths_m:
        description: Irregularity wavelengths [m].
        type: array
        minItems: 1
        items:
          type: number
          exclusiveMinimum: 0
        default: [0.5, 1.0, 1.5, 2.0]
      amplitudes_mm:
        description: Irregularity amplitudes [mm].
        type: array
        minItems: 1
        items:
          type: number
          minimum: 0
        default: [0.25, 0.5, 0.75, 1.0]
      batch_size:
        description: Cases solved by one Snakemake job (each case still writes its own file);
          a job holds whole groups of cases that share everything but the irregularity (one
          speed), which run together in the batched kernel.
        type: integer
        minimum: 1
        default: 128
      repro_sample:
        description: Number of cases the reproducibility check recomputes and compares bitwise.
        type: integer
        minimum: 1
        default: 4
      name:
        description: >-
          Name of the study: its files go to results/NAME/ (and its logs to logs/NAME/), so
          that studies with other physics never overwrite each other. null is the default
          study, in results/ itself. Letters, digits, '_' and '-', at most 100 (a file name
          has at most 255 bytes); not the name of a folder of the default study.
        type: [string, "null"]
        pattern: "^[A-Za-z0-9][A-Za-z0-9_-]*$"
        maxLength: 100
        not:
          enum: [cases, figures, repro, benchmarks, verification, report]
        default: null
      axes:
        description: >-
          More study axes, beside speed x wavelength x amplitude: dotted config keys, each
          with the list of values the study sweeps (for example vehicle.wheelset_mass with the
          values 1500 and 2003, in the unit of the key, kg).
          Every case is the config with one value of every axis applied; the case path names
          each value (key~value). Keys of the study section cannot be axes. A list entry is
          named by its index in brackets, e.g. soil.layers[0].shear_wave_speed (the top
          layer's shear wave speed, m/s).
        type: object
        propertyNames:
          pattern: "^[a-z_]+(\\.[a-z_0-9]+(\\[[0-9]+\\])*)+$"
          not:
            pattern: "^study\\."
        additionalProperties:
          type: array
          minItems: 1
          items:
            type: [number, integer, string, boolean]
        default: {}
