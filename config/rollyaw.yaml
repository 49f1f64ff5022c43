# rollyaw_node parameters (ROS 2 params file).
#
#   ros2 run rollyaw_ros rollyaw_node --ros-args --params-file $(ros2 pkg prefix rollyaw_ros)/share/rollyaw_ros/config/rollyaw.yaml
#
# Keyed '/**' so that it applies to the node under any name and namespace (-r __ns:=/ship1, -r __node:=...);
# to configure one node of several, key a copy '/ship1/rollyaw_node' instead.
#
# Units are SI (REP-103): rad, rad/s, m, s, Hz. Write every floating-point value with a decimal point
# (20.0, not 20) and every integer without one (14, not 14.0): ROS 2 parameters are statically typed, an
# integer is refused for a double parameter and a double for an integer one.
# A double is 0.0 or at least 1.0e-04 in magnitude: `ros2 param load` re-reads each value through its
# shortest text, and 1e-05 (no decimal point) would come back as a string. Every value here survives
# `ros2 param dump` followed by `ros2 param load`.
# Ranges are enforced on startup and on every runtime change (ros2 param set /rollyaw_node <name> <value>);
# an invalid value is refused with a reason and the old value stays. Every parameter below takes effect
# at runtime without a restart, except vessel_dirs (read-only: start-up only). The node's defaults equal the
# values written here.
/**:
  ros__parameters:

    # ---------------------------------------------------------------- vessel and model
    # Vessel file (format rollyaw_vessel/1, docs/vessel_format.md): a path, or a bare file name looked up in
    # the installed share/rollyaw_ros/config/vessels. A runtime change is refused if the file does not load
    # or the current wave frequency lies outside the new vessel's coefficient table. The default is the
    # paper's 150 m vessel (Table 1) plus a documented quadratic viscous roll damping estimate (docs/seas.md);
    # baghfalaki2012_150m.yaml is the paper's data alone (the CLI's default, linear damping only).
    vessel: baghfalaki2012_150m_viscous.yaml

    # Directories the vessel parameter may load from, a list of paths (read-only: set here or with
    # --ros-args -p at start-up, never by ros2 param set). A vessel file outside them (symbolic links
    # followed) is refused without being opened, so a remote `ros2 param set vessel` cannot make the node
    # read any file its user can. A relative entry is relative to the package's share directory
    # (share/rollyaw_ros, installed or the source tree); 'config/vessels' holds the shipped vessel files.
    # To add the ship's own directory: ['config/vessels', '/opt/ship/vessels'].
    vessel_dirs: ['config/vessels']

    # Largest vessel file the node reads, bytes (integer), [1024, 67108864]. A larger file is refused before
    # it is read. Files are parsed off the executor thread, but parsing still costs time (about 0.3 s for
    # 256 KiB, 1.2 s for 1 MiB of YAML with the safe reader; docs/node.md), so keep the limit near what vessel
    # files need: 262144 bytes holds a 1000-row coefficient table, and vessel files are usually a few kB.
    vessel_max_bytes: 262144

    # Which normalized terms the group model keeps (paper's Table 3): A (|term| > 1.0), B (> 0.1),
    # C (> 0.01), full (every term), or custom (use 'threshold' below). One of: A, B, C, full, custom.
    case: C

    # Classification threshold on the normalized coefficients of Eq. (35), used only when case is custom.
    # Dimensionless, [0.0, 10.0]. 0.0 is the same as case full.
    threshold: 0.01

    # ---------------------------------------------------------------- timing and forecast
    # Rate of the timer that propagates the filter and publishes rollyaw/state and rollyaw/forecast.
    # Hz, [0.1, 200.0].
    update_rate: 20.0

    # Longest forecast offset published in rollyaw/forecast. s, [0.0, 600.0]; 0.0 publishes no rows.
    forecast_horizon: 30.0

    # Spacing of the forecast rows (offsets step, 2 step, ... <= horizon; at most 600 rows).
    # s, [0.01, 60.0].
    forecast_step: 1.0

    # ---------------------------------------------------------------- filter: which one
    # spectral (default): the issue-12 filter, a bank of narrow-band wave components forcing roll and yaw
    # through the coupled RAO at their own frequencies, adaptive process noise, heel and turn-rate states,
    # covariance inflation on gate lock-out (docs/kalman.md, "Spectral filter"). group: the issue-5 filter
    # on the group model at the wave frequency. A runtime change restarts the filter from its prior.
    filter_model: spectral

    # Spectral filter: wave components of a spectral sea, at equal-energy quantiles of the roll response
    # spectrum (a regular wave has one component; the free roll mode is always added). Integer, [1, 16].
    # The predict+update cost grows as (3 + 4 (components + 1))^3.
    components: 14

    # Spectral filter: noise density (square root of the PSD) of the random walk of the roll bias (static
    # heel: wind, cargo, a list). rad/s^0.5, [0.0, 1.0]. 0.0001 (a PSD of 1.0e-08 rad^2/s) lets the heel
    # move by about 0.1 deg per minute.
    heel_noise: 0.0001

    # Spectral filter: noise density of the white noise on the heading acceleration before adaptation (the
    # turn-rate state takes course changes; the yaw noise scale multiplies this). rad/s^1.5, [0.0, 1.0];
    # 0.000316227766017 is a PSD of 1.0e-07 rad^2/s^3.
    turn_accel_noise: 0.000316227766017

    # Spectral filter: the published heading's variance (rollyaw/state). The turn model allows course changes a
    # held heading does not make, so on a ship that holds its course the model's claim is 1/rho of the actual
    # error variance (rho 0.75-0.78 at the defaults, in closed form). 0.0 publishes the model's claim (right
    # for a ship that turns as modelled), 1.0 a held heading's actual variance, 0.5 their geometric mean
    # (+-2 sigma covers 93.8-96.8 % in both limits at 10 Hz; docs/kalman.md, "The heading's claim"). [0.0, 1.0].
    heading_hold_weight: 0.5

    # Spectral filter: time constant of the component-variance adaptation (each component's roll variance
    # follows its estimated power). s, [0.0, 3600.0]; 0.0 turns it off.
    adapt_time: 60.0

    # Spectral filter: time constant of the roll and yaw noise scales, matched to the forecast errors at
    # adapt_horizon (bounded to [1/100, 100]). s, [0.0, 3600.0]; 0.0 turns it off.
    nis_time: 60.0

    # Spectral filter: the noise scales calibrate the forecast this far ahead. s, [0.0, 60.0].
    adapt_horizon: 5.0

    # Spectral filter: time constant of each component's frequency tracking (phase-locked loop inside its
    # band). s, [0.0, 3600.0]; 0.0 keeps the frequencies fixed.
    frequency_time: 30.0

    # Spectral filter: gated IMU updates in a row before the covariance is inflated (x4 per further gated
    # update) and the update retried. Integer, [1, 1000].
    inflate_after: 2

    # Spectral filter: gated IMU updates in a row that reset the filter to its prior, the counted last
    # resort (filter_lockout_restarts). Integer, [1, 1000000].
    reset_after: 50

    # ---------------------------------------------------------------- filter: process noise
    # Group filter only (filter_model: group; the spectral filter ignores the next three and
    # heading_time_constant). Noise density (square root of the power spectral density) of the white noise
    # on roll acceleration (what the model misses: wave irregularity, wind, non-linear damping). rad/s^1.5, [0.0, 10.0];
    # 0.001 is a PSD of 1.0e-06 rad^2/s^3.
    roll_accel_noise: 0.001

    # Noise density of the white noise on yaw acceleration (rudder, current, wind). rad/s^1.5, [0.0, 10.0];
    # 0.0001 is a PSD of 1.0e-08 rad^2/s^3.
    yaw_accel_noise: 0.0001

    # Noise density of the random walk of each wave state (slow drift of the wave's phase and amplitude away
    # from a pure sinusoid). m/s^0.5, [0.0, 10.0]; 0.001 is a PSD of 1.0e-06 m^2/s.
    wave_noise: 0.001

    # ---------------------------------------------------------------- filter: measurement noise and gate
    # Standard deviation of the IMU roll angle. rad, [0.0001, 1.0]. 0.008727 rad = 0.5 deg.
    roll_sigma: 0.008726646259971648

    # Standard deviation of the IMU heading (yaw). rad, [0.0001, 1.0]. 0.008727 rad = 0.5 deg.
    yaw_sigma: 0.008726646259971648

    # Chi-square gate on IMU updates: an update whose normalized innovation squared exceeds the
    # chi2(2) quantile of this probability is rejected and counted (rejected_imu_gated in the inputs
    # diagnostic). Dimensionless, [0.5, 1.0]; 1.0 disables the gate.
    gate_probability: 0.999

    # Group filter only. Low-pass time constant that defines the mean heading; the yaw in rollyaw/forecast is the yaw about
    # this mean, the yaw in rollyaw/state the full heading. s, [1.0, 36000.0].
    heading_time_constant: 120.0

    # A runtime change of any filter parameter above takes effect at the next step; the filter keeps its
    # state and covariance (as it does for model and timing parameters).

    # ---------------------------------------------------------------- resonance warning
    # Resonance WARN while |omega/wn - 1| < resonance_band, wn the coupled natural frequency of Eq. (31) at
    # the current wave frequency. Dimensionless, [0.0, 1.0]; 0.1 = within 10 % of resonance.
    resonance_band: 0.1

    # Resonance WARN when the predicted steady roll amplitude |Z4c(omega)| * D exceeds this.
    # rad, [0.0, pi]. 0.2618 rad = 15 deg.
    roll_warning_angle: 0.2618

    # Resonance ERROR when the predicted steady roll amplitude exceeds this. rad, [0.0, pi], and
    # >= roll_warning_angle. 0.5236 rad = 30 deg.
    roll_limit_angle: 0.5236

    # ---------------------------------------------------------------- sea state (docs/node.md, "Sea state")
    # Which sea-state inputs the node uses. regular: wave/frequency and wave/amplitude (one regular wave).
    # spectral: wave/significant_height and wave/peak_period (a JONSWAP sea with gamma below), or a
    # tabulated wave/spectrum (a fresh one wins over Hs/Tp). auto: the spectral sea while its inputs are fresh
    # (within their timeouts), else the regular wave. One of: auto, regular, spectral.
    sea_mode: auto

    # JONSWAP peak enhancement factor of the sea given by wave/significant_height and wave/peak_period.
    # Dimensionless, [1.0, 20.0]; 1.0 = Pierson-Moskowitz, 3.3 = the mean JONSWAP value.
    gamma: 3.3

    # Pair rule: frequency and amplitude (and significant height and peak period) are applied together.
    # A change of one waits for its partner's next message (a repeated value confirms) at most this long,
    # then it is applied alone; a partner message that came just before it (less than 0.1 s and half a
    # cycle earlier: a sensor that sends the amplitude first) is its partner. s, [0.0, 60.0]; 0.0 applies
    # every value at once.
    sea_pair_timeout: 2.0

    # Spectral sea: the resonance diagnostic judges the sea by the probability that |roll| exceeds
    # roll_limit_angle at least once within this duration (Rice upcrossing rate, Poisson; also on
    # rollyaw/sea_statistics). s, [1.0, 86400.0]; 3600.0 = the next hour.
    exceedance_duration: 3600.0

    # Spectral sea: resonance WARN when that exceedance probability reaches this. Dimensionless, [1.0e-04, 1.0].
    exceedance_warning_probability: 0.01

    # Spectral sea: resonance ERROR when the exceedance probability reaches this. Dimensionless,
    # [1.0e-04, 1.0], and >= exceedance_warning_probability.
    exceedance_error_probability: 0.1

    # ------------------------------------------- sea state from the IMU (docs/node.md, "Sea state from the IMU")
    # Where the sea state comes from. auto (default): the wave/* topics while fresh (within their timeouts),
    # else the IMU estimate (docs/seastate.md; usable after sea_min_window), so a ship without wave sensors
    # gets a sea state and one whose sensor fails keeps one; with sea_mode regular auto uses the topics only
    # (the estimate is a spectral sea). topics: the wave/* inputs only. imu: the IMU estimate only (wave/*
    # messages are checked but not used; needs sea_mode auto or spectral). The IMU is analysed in every mode
    # (rollyaw/sea_state_estimate and the stability status). One of: topics, imu, auto.
    sea_state_source: auto

    # IMU window the sea state and GM are estimated from; a change restarts the window. A held estimate
    # (the latest ones invalid) is reported stale after this age. s, [60.0, 7200.0].
    sea_window: 1200.0

    # IMU data needed before an estimate can be valid. s, [60.0, 7200.0], and <= sea_window.
    sea_min_window: 300.0

    # How often the worker thread re-estimates from the window (0.2-1 s of one core each time).
    # s, [0.0, 3600.0]; 0.0: never (the stability status stays unknown).
    sea_estimate_period: 30.0

    # Stability WARN when the GM the roll implies differs from the vessel file's by this fraction or more
    # (the estimator's verdict: significant at 2 sigma and the tolerance inside the interval).
    # Dimensionless, [0.01, 0.9]; 0.10 = 10 %.
    gm_tolerance: 0.1

    # Self-calibration: when the IMU estimate's GM is clear evidence (valid, a verdict, sigma at most
    # calibration_gm_sigma of the GM, more than 2 sigma from the model's GM, and within calibration_max_change
    # of the vessel file's), the model the node runs (RAO, natural frequencies, resonance rule, filter) takes
    # that GM, and a clear extra roll damping too; published on rollyaw/calibration and in the model status.
    # The stability status still compares the estimate with the vessel file's GM. true or false.
    self_calibration: true

    # Self-calibration: largest GM sigma used, as a fraction of the GM. Dimensionless, [0.005, 0.5].
    calibration_gm_sigma: 0.05

    # Self-calibration: largest |GM / GM of the vessel file - 1| applied; beyond it the difference is reported
    # and not applied (the file is wrong in more than its GM). Dimensionless, [0.05, 0.9].
    calibration_max_change: 0.5

    # ---------------------------------------------------------------- inputs
    # An input silent for longer than its timeout is reported stale in the inputs diagnostic (WARN, for the
    # inputs the sea_mode uses); the node keeps propagating with the last good values. In sea_mode auto the
    # spectral sea is used while wave/significant_height and wave/peak_period (or wave/spectrum) are fresh.
    # s, [0.1, 3600.0] (imu: [0.01, 3600.0]; spectrum: [0.1, 36000.0]).
    frequency_timeout: 5.0
    amplitude_timeout: 5.0
    significant_height_timeout: 5.0
    peak_period_timeout: 5.0
    spectrum_timeout: 60.0
    imu_timeout: 1.0

    # ---------------------------------------------------------------- the ship underway (issue 24)
    # The speed through the water, m/s (forward positive), from velocity (geometry_msgs/TwistStamped,
    # twist.linear.x in the body frame) or odom (nav_msgs/Odometry, twist.twist.linear.x in the child frame):
    # reported stale after this silence, s, [0.1, 3600.0]; the last speed is kept. Without either the ship
    # is taken at rest (speed 0), as the model status says.
    speed_timeout: 10.0

    # wave/direction (std_msgs/Float64, rad): the direction the waves come FROM, in this convention: enu
    # (counter-clockwise from east, like the heading of rollyaw/state; REP 103) or compass (clockwise from
    # north). One of: enu, compass. Without it the sea is taken beam-on (encounter angle 90 deg).
    wave_direction_convention: enu

    # wave/direction is reported stale after this silence, s, [0.1, 36000.0]; the last direction is kept.
    wave_direction_timeout: 60.0

    # ---------------------------------------------------------------- a ship the node knows nothing about
    # The data-driven model (issue 23; docs/kalman.md, The data-driven model): auto runs the spectral filter
    # on the roll and yaw response the IMU measures (no vessel model, no sea state) until a sea state arrives,
    # so the node publishes a filtered state and a forecast from the first minute on any ship, and hands over
    # to the vessel model without a jump; off: nothing is published before a sea state. One of: auto, off.
    motion_model: auto

    # Data-driven model: the IMU window its response is identified on, s, [60.0, 7200.0]; the data needed for
    # the first identification (the first forecast), s, [20.0, 3600.0], at most motion_window; how often it is
    # re-identified, s, [1.0, 3600.0].
    motion_window: 600.0
    motion_min_window: 50.0
    motion_period: 30.0

    # The model arbiter (issue 23; docs/any_ship.md, The model arbiter), while the sea state in use is the IMU
    # estimate (a sea state on the wave topics keeps the vessel model): the model not in use (the data-driven
    # model beside the vessel model, or the vessel model at its latest sea state beside the data-driven one) runs as a shadow filter on the same IMU samples, and both 5 s roll forecasts are scored
    # against the IMU, forgotten over motion_arbiter_window s, [0.0, 7200.0] (0: no arbiter); the shadow takes
    # over when the model in use's RMS error exceeds the shadow's by more than motion_arbiter_margin, a
    # fraction, [0.0, 1.0] (after 60 scored forecasts since the shadow started, 180 for the vessel
    # model's). One estimate that no longer contradicts the vessel file hands the vessel model to this rule.
    motion_arbiter_window: 300.0
    motion_arbiter_margin: 0.1

    # Forecast blend (issues 23, 26; docs/kalman.md, The forecast blend): the roll forecast published is the
    # filter's blended with a linear predictor learnt online from the IMU roll alone (a direct regression on
    # the last 16 s and Burg's AR of the same order iterated, refitted every 10 s on the last 900 s), by the
    # least-squares weights of the three forecasts scored against the IMU at 1-30 s (summing below 1 where none
    # knows much: towards the mean roll),
    # forgotten over forecast_blend_window s, [0.0, 7200.0], after 60 scored forecasts; the forecast variance
    # is calibrated on the same scores after 120 (below 5 s ahead after 120 x h / 5, not before 60).
    # 0: the filter's forecast alone.
    forecast_blend_window: 600.0

    # Guidance to the master (IMO MSC.1/Circ.1228; docs/node.md, Guidance): the polar table of the current
    # spectral sea over speed and encounter angle (rollyaw/guidance), recomputed in a worker thread when the
    # sea or the model changes, at most every guidance_period s; the guidance status gives the hazards at the
    # present speed and encounter angle and the nearest course or speed change that clears them.
    # s, [0.0, 86400.0]; 0: no guidance.
    guidance_period: 300.0

    # Guidance: the polar table's highest speed and its speed step, m/s, [0.5, 30.0] and [0.1, 10.0]
    # (10 m/s = 19.4 kn, 1 m/s = 1.94 kn), and its encounter-angle step, rad, [0.0175, 1.5708] (15 deg).
    guidance_max_speed: 10.0
    guidance_speed_step: 1.0
    guidance_angle_step: 0.2618

    # ---------------------------------------------------------------- decision support (issue 25)
    # Parametric roll (docs/parametric_roll.md): every IMU sample's roll and pitch feed an online detector
    # (roll^2 phase-locked to pitch at the 2:1 frequency ratio, with a growing roll: its score), a CUSUM on the
    # score and a Shewhart chart on the score itself; the alarm (rollyaw/parametric_roll, latched; the
    # parametric_roll status ERROR) when the CUSUM or the score reaches its threshold, WARN from half the CUSUM's
    # threshold or from a score half-way from the CUSUM's allowance 0.55 to its threshold. The thresholds are the
    # false-alarm design (scripts/parametric_calibrate.py): 200 h each, 100 h together, on the calibration seas.
    # parametric_roll_by_rate true: the design at the IMU rate the detector measures (CUSUM 0.48; score 1.24 at
    # 1 Hz, 1.14 at 10 Hz and above, log-linear between); false: the two thresholds below (dimensionless,
    # [0.05, 100.0] and [0.6, 100.0]; 0.48 and 1.24 are the largest designs). A change of any of the three
    # restarts the detector (10 roll periods of warm-up).
    parametric_roll_by_rate: true
    parametric_roll_threshold: 0.48
    parametric_roll_score_threshold: 1.24

    # Quiet windows (docs/parametric_roll.md, Quiet windows): from the published roll forecast's joint Gaussian, the
    # probability that |roll| stays below quiescence_roll_limit (rad, [0.001, 1.0]; 0.0436 rad = 2.5 deg, the
    # STANAG 4154 figure) for quiescence_window s ([0.5, 300.0], at most quiescence_horizon), for every window
    # start up to quiescence_horizon s ahead ([1.0, 600.0]), and the expected wait for the first quiet one;
    # computed and published on rollyaw/quiescence every quiescence_period s ([0.0, 3600.0]; 0: never). With
    # quiescence_roll_rate_limit (rad/s, [0.0, 1.0]; 0.0175 rad/s = 1 deg/s; 0: off) a quiet window also keeps
    # |roll rate| below it: the rate of each forecast roll path by differences on the 0.5 s grid.
    quiescence_roll_limit: 0.0436
    quiescence_roll_rate_limit: 0.0
    quiescence_window: 10.0
    quiescence_horizon: 60.0
    quiescence_period: 1.0

    # Fuse the imu topic's roll and heading into the filter whenever it arrives. false: propagate the model
    # only (the IMU is still checked and counted, and its staleness is not a warning).
    use_imu: true

    # Whether this ship has an IMU on the imu topic. false: no IMU is a normal, model-only setup (the inputs
    # status stays OK and says "model-only estimate"); true: an IMU never received is a WARN. Either way an
    # IMU that was received and then falls silent past imu_timeout is a WARN (the sensor was lost).
    imu_required: false

    # Frame convention of the imu orientation. enu: REP 103 / REP 105 (body x forward, y left, z up, in an
    # east-north-up world; yaw counter-clockwise from east). ned: the marine / aerospace convention (body
    # x forward, y right, z down, in a north-east-down world; heading clockwise from north), converted with
    # roll_ENU = roll_NED, pitch_ENU = -pitch_NED, yaw_ENU = pi/2 - heading_NED. The node's outputs are ENU.
    # The IMU's header.frame_id is not used (no TF): an IMU whose axes are not the ship's body axes is described
    # by the three angles below.
    imu_convention: enu

    # An IMU mounted rotated in the ship: its body axes are the ship's body axes (of imu_convention: FLU for
    # enu, FRD for ned) turned by Rz(yaw) Ry(pitch) Rx(roll); the node takes the ship's attitude from the IMU's
    # orientation q_WI as q_WI q_SI* before anything else. rad: roll and yaw in [-3.1416, 3.1416], pitch in
    # [-1.5708, 1.5708]. Examples: 3.1416, 0.0, 0.0 an IMU mounted upside down; 0.0, 0.0, 1.5708 one whose x
    # axis points to port (enu). 0.0, 0.0, 0.0: aligned (the orientation used as it is). Runtime-settable: the
    # ship's attitude changes from the next IMU message on (the filter sees a step if the angles were wrong).
    # Not applied to rollyaw replay's CSV angle columns, which are the ship's angles already.
    imu_mounting_roll: 0.0
    imu_mounting_pitch: 0.0
    imu_mounting_yaw: 0.0

    # ---------------------------------------------------------------- output
    # header.frame_id of rollyaw/state (the body frame whose attitude it gives), rollyaw/forecast and
    # rollyaw/rao. Non-empty, no spaces, no leading '/'.
    frame_id: base_link

    # hardware_id of the diagnostic statuses: the unit this node serves, e.g. the ship's name or hull number.
    # Printable, at most 200 characters; empty: the vessel file's name.
    hardware_id: ''

    # Period of /diagnostics: statuses '<node>: resonance', '<node>: inputs', '<node>: model', <node> the
    # node's fully qualified name without the leading '/' (rollyaw_node, ship1/rollyaw_node).
    # s, [0.05, 60.0].
    diagnostic_period: 1.0

    # Period of the one-line INFO summary in the log (omega, group, predicted roll amplitude, resonance).
    # s, [0.0, 3600.0]; 0.0 turns it off. Resonance level changes are always logged (WARN / ERROR / INFO;
    # a level flapping faster than every 2 s is logged once per 2 s with a count).
    summary_period: 5.0
