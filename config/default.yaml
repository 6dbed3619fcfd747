# goalkeeper configuration: every key with its default value.
# Written by `goalkeeper config defaults` from the struct defaults in include/gk/*/config.hpp;
# regenerate it with `goalkeeper config defaults > config/default.yaml`, do not edit it.
# A configuration file needs only the keys it changes: the others keep these defaults.

# RealSense D435 and its mounting
camera:
  name: front  # label used in logs and messages
  rate: 60.0  # frames per second
  position: [-0.33, 0.0, 0.35]  # m, optical centre in world frame [x, y, z]
  roll_deg: 0.0  # degrees about the optical axis
  pitch_deg: 18.0  # degrees, positive looks down
  yaw_deg: 0.0  # degrees, positive looks left

  # colour stream intrinsics (a real D435 at 640x480)
  color:
    width: 640  # pixels
    height: 480  # pixels
    fx: 613.2  # pixels, focal length along x
    fy: 613.42  # pixels, focal length along y
    cx: 319.94  # pixels, principal point x
    cy: 239.18  # pixels, principal point y

  # depth stream intrinsics (a real D435 at 640x480)
  depth:
    width: 640  # pixels
    height: 480  # pixels
    fx: 390.43  # pixels, focal length along x
    fy: 390.43  # pixels, focal length along y
    cx: 331.39  # pixels, principal point x
    cy: 242.19  # pixels, principal point y

  min_range: 0.155  # m, nearest valid depth
  max_range: 4.0  # m, farthest depth used
  baseline: 0.05  # m, stereo baseline
  subpixel: 0.08  # pixels, subpixel disparity RMS
  latency: 0.04  # s, mid-exposure to delivery to the planner
  depth_to_color: [0.01431, 0.0006, 0.00061]  # m, depth-to-colour translation [x, y, z]

# more cameras (up to two), each calibrated into the same world frame
extra_cameras: []

# ball detection
vision:
  # world-frame volume mask: only balls inside it are reported
  volume:
    x_min: 0.0  # m, world frame
    x_max: 3.0  # m, world frame
    y_min: -1.0  # m, world frame
    y_max: 1.0  # m, world frame
    z_min: -0.05  # m, world frame
    z_max: 0.1  # m, world frame

  # the report's ball detector
  detector:
    # HSV range of green balls
    green:
      h_min: 35  # OpenCV hue 0..180 (degrees / 2)
      h_max: 85  # OpenCV hue 0..180; below h_min wraps through red
      s_min: 90  # saturation 0..255
      s_max: 255  # saturation 0..255
      v_min: 60  # value 0..255
      v_max: 255  # value 0..255

    # HSV range of blue balls
    blue:
      h_min: 95  # OpenCV hue 0..180 (degrees / 2)
      h_max: 130  # OpenCV hue 0..180; below h_min wraps through red
      s_min: 110  # saturation 0..255
      s_max: 255  # saturation 0..255
      v_min: 50  # value 0..255
      v_max: 255  # value 0..255

    # HSV range of orange balls
    orange:
      h_min: 5  # OpenCV hue 0..180 (degrees / 2)
      h_max: 22  # OpenCV hue 0..180; below h_min wraps through red
      s_min: 120  # saturation 0..255
      s_max: 255  # saturation 0..255
      v_min: 90  # value 0..255
      v_max: 255  # value 0..255

    dilate_1: 3  # pixels, first dilation kernel (odd)
    erode_1: 3  # pixels, first erosion kernel (odd)
    erode_2: 5  # pixels, second erosion kernel (odd)
    dilate_2: 7  # pixels, second dilation kernel (odd)
    erode_3: 3  # pixels, last erosion kernel (odd)
    min_blob_pixels: 12  # colour pixels a blob needs
    min_points: 12  # depth points a prototype needs
    ball_radius: 0.02135  # m, known ball radius
    merge_distance: 0.02135  # m, prototypes closer than this merge
    prune_distance: 0.0427  # m, smaller prototypes this near a larger one are dropped
    ransac_iterations: 64  # RANSAC sphere hypotheses per prototype
    ransac_threshold: 0.006  # m, inlier distance from the sphere
    ransac_threshold_rms: 2.0  # inlier distance in multiples of the depth RMS at the ball's range, if larger
    min_inlier_ratio: 0.6  # inlier fraction a ball needs
    min_coverage: 0.5  # lateral RMS spread of a ball's points, as a fraction of a whole ball's r / sqrt(2)
    min_color_fill: 0.8  # fraction of a ball's blob pixels in its HSV range
    center: sphere_fit  # sphere_fit (true centre) or centroid (the report's)
    range_noise_scale: 5.0  # covariance reported: range sigma = this * depth RMS / sqrt(points)
    lateral_noise_px: 0.5  # covariance reported: pixels across the line of sight
    range_noise_correlation_px: 0.0  # covariance reported: pixels, correlation length of the depth noise (points average as 1 + N / (4 pi l^2)); 0 = independent
    range_noise_subpixel_slope: 0.0  # covariance reported: px of disparity RMS per m beyond range_noise_subpixel_knee, on top of camera.subpixel
    range_noise_subpixel_knee: 0.5  # covariance reported: m, range up to which the subpixel is camera.subpixel
    range_noise_reject: 0.0  # covariance reported: m, range error beyond which the fit fails (the variance is the normal's truncated there); 0 = none
    lateral_depth_fraction: 0.0  # covariance reported: across the line of sight, this * depth RMS per axis on top of lateral_noise_px
    ransac_seed: 1  # seed of RANSAC sampling
    ignore_points_behind: false  # inlier ratio and coverage over the points not behind the fitted centre (a blurred ball's smear over the felt)
    depth_refit_iterations: 0  # refits of the centre on the ball's own depth pixels around the fit, whatever their colour; 0 = none
    depth_refit_band: 0.01  # m, from the sphere's surface, of the refit's depth points
    felt_height: 0.005  # m, world height below which ignore_points_behind and the refit take a point for the felt
    depth_refit_max_range: 1.5  # m, camera depth beyond which the refit is not made
    min_center_height: -10.0  # m, world height below which a fitted centre is dropped
    smear_variance_scale: 0.0  # covariance reported: this * the points' lateral variance beyond a still ball's r^2 / 4, along their principal axis

  # extrinsic calibration: ground planes and three balls at known places
  calibration:
    plane_samples: 150  # ground-plane fits to collect
    ball_samples: 150  # detections of each ball to collect
    green: [0.758, -0.218, 0.02135]  # m, world frame, true centre of the green ball [x, y, z]
    orange: [0.758, 0.218, 0.02135]  # m, world frame, true centre of the orange ball [x, y, z]
    blue: [1.9, 0.0, 0.02135]  # m, world frame, true centre of the blue ball [x, y, z]
    ground_mask_height: 0.06  # m, depth points below this are ground candidates
    plane_max_range: 1.5  # m, ground candidates farther than this are left out
    plane_ransac_iterations: 200  # RANSAC iterations of the plane fit
    plane_ransac_threshold: 0.01  # m, inlier distance from the plane
    plane_min_inlier_ratio: 0.5  # inlier share a ground plane needs
    plane_max_points: 4000  # ground candidates sampled per frame
    cluster_height: 0.01  # m, cluster radius for heights
    cluster_angle_deg: 1.0  # degrees, cluster radius for roll and pitch
    cluster_ball: 0.02  # m, cluster radius for ball centres
    cluster_iterations: 10  # iterations of the cluster outlier rejection
    seed: 1  # seed of the plane fit's RANSAC

# central planner
planner:
  kind: kalman  # kalman (filter + intercept), seed (the report's), oracle (true ball states, sim only) or none
  inner_radius: 0.1  # m, inner semicircle of the target zone
  outer_radius: 0.175  # m, outer semicircle of the target zone

  # ball tracker (report II.B.2); kalman uses its odds and first-sighting gate
  tracker:
    coordinate_history: 5  # samples in the coordinate history
    velocity_history: 5  # samples averaged into the velocity
    match_radius: 0.12  # m, detection-to-ball correspondence gate
    max_speed: 5.0  # m/s, fastest ball a new track's gate allows for
    odds_initial: 0.0  # odds of a new ball
    odds_hit: 1.0  # odds added on a matched detection
    odds_miss: 1.0  # odds subtracted on a frame without a match
    odds_max: 5.0  # upper bound of the odds
    odds_remove: -2.0  # a ball is removed below these odds
    odds_confirm: 1.0  # a ball is acted on from these odds

  # kalman: extended Kalman filter per ball
  filter:
    decel_prior: 0.35  # m/s^2, prior mean of the rolling deceleration
    decel_prior_sigma: 0.15  # m/s^2, prior standard deviation of it
    accel_noise: 0.001  # m^2/s^3, white acceleration noise density
    decel_noise: 0.01  # m^2/s^5, random walk density of the deceleration
    fallback_sigma: 0.01  # m, detection sigma when it carries no covariance
    gate_chi2: 13.8  # squared Mahalanobis gate of a detection (2 dof)
    moving_chi2: 9.21  # squared Mahalanobis distance of the velocity from rest (2 dof) from which a ball counts as moving (0: always)
    noise_adapt_rate: 0.1  # rate the per-ball detection noise scale follows the innovations (0: off)
    max_noise_scale: 16.0  # upper bound of the detection noise scale
    min_noise_scale: 0.01  # lower bound of the detection noise scale
    manoeuvre_accel_noise: 2.5  # m^2/s^3, acceleration noise of the manoeuvring model (0: rolling model alone)
    manoeuvre_decel_noise: 0.01  # m^2/s^5, deceleration random walk of the manoeuvring model
    surface_adapt_rate: 0.1  # rate each well-observed ball moves the deceleration prior of the next (0: off)
    model_switch_time: 0.5  # s, mean time between switches of the motion model
    timestamps: exposure  # exposure (frame's mid-exposure time) or arrival (arrival minus camera_latency)
    camera_latency: 0.04  # s, mid-exposure to arrival, for timestamps: arrival

  # kalman and oracle: choosing where the paddle meets the ball
  intercept:
    choice: earliest  # kalman: earliest (first point the ball reaches in time) or slack (the one the arm reaches soonest)
    sample_step: 0.01  # m between candidate points on a path
    time_margin: 0.03  # s the paddle must be in place before the ball (the floor)
    margin_sigmas: 1.0  # kalman: margin of this many std devs of ball arrival time and reach time (0: time_margin alone)
    reach_tolerance_deg: 1.5  # degrees, a joint within this has arrived
    command_latency: 0.006  # s, plan to goals at the servos
    goal_half_width: 0.175  # m, half width of the goal mouth
    threat_margin: 0.03  # m beyond the goal a path still threatens
    hold_time: 0.05  # s sooner a new point must be to replace the current one
    horizon: 3.0  # s of predicted path considered
    ball_radius: 0.02135  # m, ball radius

  # kalman and oracle: where a blocked ball is sent
  rebound:
    mode: away  # block, thrower, away or point
    x: 1.5  # m, world frame, rebound target for mode point
    y: 0.0  # m, world frame, rebound target for mode point
    max_angle_deg: 30.0  # degrees the paddle may turn from facing the ball
    restitution: 0.6  # ball-on-paddle restitution the aim assumes

  # kalman: the servos' real speed and acceleration learnt from the arm's reported angles
  reach_learning:
    enabled: true  # learn the servos' speed and acceleration and time intercepts with them
    window: 0.02  # s of reported positions in one fitted stretch
    prior_sigma: 0.15  # fraction, prior std dev of the speed and acceleration scales
    model_noise: 0.15  # rad/s, velocity error allowed beyond the position ticks'
    min_speed_fraction: 0.2  # fraction of no-load speed a joint must move at for a stretch to count
    outlier_sigmas: 3.0  # residuals beyond this many sigma are down-weighted
    memory: 30.0  # s of fitted motion over which old evidence fades
    goal_lag: 0.015  # s, a planned goal to acting on the servo, at most
    min_scale: 0.3  # lower bound of a learnt scale
    max_scale: 3.0  # upper bound of a learnt scale
    retime_threshold: 0.02  # fraction a scale moves before the reach model is retimed

# arm geometry, servos and controller
arm:
  upper_length: 0.1  # m, shoulder to elbow
  fore_length: 0.1  # m, elbow to wrist
  paddle_width: 0.09  # m, paddle face width
  paddle_thickness: 0.012  # m, paddle thickness
  paddle_offset: 0.03  # m, wrist axis to paddle face centre
  link_width: 0.036  # m, link footprint width
  height: 0.05  # m, height of links and paddle above the ground
  link_clearance: 0.05  # m, felt to the links' underside
  control_rate: 200.0  # Hz, controller cycle rate
  bus_watchdog_ms: 100.0  # ms a Protocol 2.0 servo waits for a packet before it stops (bus watchdog, 20 ms steps; 0: off)
  way_tie_tolerance_deg: 5.0  # degrees, Way 1/Way 2 travel difference treated as a tie

  # ready pose of the paddle
  ready:
    x: 0.13  # m, paddle centre, world frame
    y: 0.0  # m, paddle centre, world frame
    heading_deg: 0.0  # degrees, paddle facing direction

  # joint angles parked at on shutdown (servo home), torque then off
  home:
    shoulder_deg: 0.0  # degrees, shoulder angle at home
    elbow_deg: 0.0  # degrees, elbow angle at home
    wrist_deg: 0.0  # degrees, wrist angle at home

  # zones the arm never enters: the base around the shoulder, the frame behind it
  keepout:
    radius: 0.053  # m, forearm and paddle keep this far from the shoulder axis (0: off)
    x_min: -0.03  # m, frame B: elbow, wrist, links and paddle stay at x >= x_min
    path_samples: 16  # poses checked along the joint-space path to a goal

  # shoulder joint (theta0)
  shoulder:
    id: 1  # Dynamixel id
    model: mx28  # servo model: ax12a or mx28
    min_deg: -110.0  # degrees, lower joint limit
    max_deg: 110.0  # degrees, upper joint limit
    zero_offset_deg: 180.0  # degrees, servo angle at joint zero
    direction: 1  # +1 or -1, servo angle sign relative to joint angle
    max_acceleration: 330.0  # rad/s^2, stall torque / inertia
    command_delay: 0.004  # s, goal written to motion starting
    proportional_band_deg: 22.5  # degrees of error at which the drive saturates (P gain / compliance slope)

  # elbow joint (theta1)
  elbow:
    id: 2  # Dynamixel id
    model: mx28  # servo model: ax12a or mx28
    min_deg: -150.0  # degrees, lower joint limit
    max_deg: 150.0  # degrees, upper joint limit
    zero_offset_deg: 180.0  # degrees, servo angle at joint zero
    direction: 1  # +1 or -1, servo angle sign relative to joint angle
    max_acceleration: 600.0  # rad/s^2, stall torque / inertia
    command_delay: 0.004  # s, goal written to motion starting
    proportional_band_deg: 22.5  # degrees of error at which the drive saturates (P gain / compliance slope)

  # wrist joint (theta2)
  wrist:
    id: 3  # Dynamixel id
    model: ax12a  # servo model: ax12a or mx28
    min_deg: -150.0  # degrees, lower joint limit
    max_deg: 149.7  # degrees, upper joint limit
    zero_offset_deg: 150.0  # degrees, servo angle at joint zero
    direction: 1  # +1 or -1, servo angle sign relative to joint angle
    max_acceleration: 470.0  # rad/s^2, stall torque / inertia
    command_delay: 0.004  # s, goal written to motion starting
    proportional_band_deg: 9.4  # degrees of error at which the drive saturates (P gain / compliance slope)

# simulator
sim:
  preset: ideal  # ideal, realistic or hard: a world's settings beneath this file and --set (docs/physics.md)
  sensor: detections  # detections (camera model) or rgbd (rendered frames + detector)
  servo_bus: emulated  # emulated (driver packets into emulated servos) or direct (servo model, no packets)
  seed: 1  # seed of every random draw
  physics_dt: 0.001  # s per physics step
  velocity_iterations: 8  # Box2D velocity iterations
  position_iterations: 3  # Box2D position iterations
  base_half_length: 0.025  # m, shoulder servo footprint half length
  base_half_width: 0.018  # m, shoulder servo footprint half width
  continuous_collision: true  # Box2D continuous collision (keep true)
  colors: [orange, green, blue]  # ball colours in release order: green, blue, orange

  # golf balls
  ball:
    radius: 0.02135  # m, ball radius
    mass: 0.0459  # kg, ball mass
    rolling_decel_min: 0.25  # m/s^2, rolling deceleration, lower end
    rolling_decel_max: 0.45  # m/s^2, rolling deceleration, upper end
    sliding_decel: 3.0  # m/s^2, friction deceleration while sliding
    restitution_ball: 0.85  # restitution, ball on ball
    restitution_arm: 0.6  # restitution, ball on arm and base
    friction: 0.1  # friction coefficient at contacts
    felt_tilt_max_deg: 0.0  # deg, felt tilt per shot uniform 0..this, downhill heading uniform (curved paths); 0 = flat
    seam_kick_max: 0.0  # m/s, sideways velocity change where a ball crosses the seam, per shot uniform -this..this; 0 = no seam
    seam_x_min: 0.5  # m, world x of the seam across the pitch, lower end
    seam_x_max: 2.0  # m, world x of the seam across the pitch, upper end

  # how balls are rolled
  shots:
    release_distance_min: 1.2  # m from the arm base
    release_distance_max: 2.5  # m from the arm base
    speed_min: 1.0  # m/s, initial speed, lower end
    speed_max: 4.0  # m/s, initial speed, upper end
    goal_half_width: 0.175  # m, half width of the goal mouth
    balls_per_shot_min: 1  # balls thrown in one shot, lower end
    balls_per_shot_max: 1  # balls thrown in one shot, upper end
    balls_per_shot_weights: [1.0, 1.0, 1.0]  # relative weights of 1, 2 and 3 balls within min..max (equal = uniform)
    release_spread: 0.3  # s, spread of release times in one shot
    max_duration: 10.0  # s, a shot ends after this
    release_slip_min: 0.0  # slip at release, lower end: spin velocity (1 - slip) v0; 0 = rolling, 1 = no spin
    release_slip_max: 0.0  # slip at release, upper end
    hand_time_min: 0.0  # s after release the hand hides the ball, lower end
    hand_time_max: 0.0  # s after release the hand hides the ball, upper end
    lying_balls_min: 0  # balls lying still on the felt at a shot's start, lower end
    lying_balls_max: 0  # balls lying still on the felt at a shot's start, upper end
    lying_distance_min: 0.4  # m from the arm base, nearest lying ball
    lying_distance_max: 2.5  # m from the arm base, farthest lying ball

  # detection-level camera model
  camera_model:
    miss_probability: 0.02  # probability a visible ball is missed
    miss_correlation: 0.0  # lag-1 correlation of a ball's misses (bursts)
    depth_noise_scale: 5.0  # range noise = this * depth RMS / sqrt(depth pixels on the ball)
    min_depth_pixels: 25.0  # depth pixels a ball must cover to be detected
    min_depth_pixels_width: 0.0  # depth pixels, scale of a soft reach (logistic about min_depth_pixels); 0 = hard reach
    reach_blur_time: 0.0  # s, the soft reach counts N * 2R / (2R + speed * this) pixels; 0 = off
    lateral_noise_px: 0.5  # pixels, centre noise across the image
    occlusion_fraction: 0.5  # hidden fraction above which a ball is not seen
    depth_subpixel_slope: 0.0  # px of disparity RMS per m beyond depth_subpixel_knee in the range noise; 0 = camera.subpixel
    depth_subpixel_knee: 0.5  # m, range up to which the subpixel is camera.subpixel
    depth_noise_correlation_px: 0.0  # px, depth noise correlation: a ball's N pixels average as 1 + N / (4 pi l^2); 0 = independent
    range_reject: 0.0  # m, a centre with a larger range error is missed; 0 = off
    range_bias: 0.0  # range sigmas by which the centre is drawn nearer the camera; 0 = unbiased
    lateral_depth_fraction: 0.0  # lateral noise = this * depth RMS * |range draw| per axis, on top of lateral_noise_px; 0 = off
    blur_exposure: 0.0  # s, exposure for blur = speed * this * fx / z px; 0 = off
    miss_blur_half_px: 0.0  # px of blur at which half the balls are missed (logistic); 0 = off
    miss_blur_width_px: 3.0  # px, scale of the blur-miss logistic
    miss_blur_correlation: 0.0  # lag-1 correlation of blur misses
    blur_offset_weight: 1.0  # fraction of the colour-depth offset's lengthening of the blur time that costs recall

  # rendered D435: scene colours, lighting and depth artefacts
  render:
    felt_x_min: 0.0  # m, world frame, felt rectangle (depth sees it)
    felt_x_max: 3.0  # m, world frame, felt rectangle
    felt_y_min: -1.0  # m, world frame, felt rectangle
    felt_y_max: 1.0  # m, world frame, felt rectangle
    walls: false  # vertical felt walls at the felt's far edge and sides
    wall_height: 0.5  # m, height of the felt walls
    felt_bgr: [33.0, 35.0, 36.0]  # BGR 0..255, asphalt felt
    floor_bgr: [185.0, 190.0, 196.0]  # BGR 0..255, lab floor around the felt (no depth)
    background_bgr: [120.0, 122.0, 125.0]  # BGR 0..255, where a ray hits nothing (no depth)
    arm_bgr: [205.0, 208.0, 210.0]  # BGR 0..255, printed-plastic arm and base
    green_bgr: [40.0, 200.0, 30.0]  # BGR 0..255, green ball albedo
    blue_bgr: [220.0, 90.0, 20.0]  # BGR 0..255, blue ball albedo
    orange_bgr: [20.0, 120.0, 255.0]  # BGR 0..255, orange ball albedo
    light_direction: [-0.3, 0.2, 1.0]  # world frame, towards the light [x, y, z]
    ambient: 0.45  # fraction of albedo on surfaces facing away from the light
    color_noise: 2.0  # DN, colour sensor noise sigma per channel
    depth_noise_scale: 1.0  # scale of the D435 depth noise model
    depth_noise_in_disparity: false  # noise on the disparity (true) or on z (false)
    depth_subpixel_slope: 0.0  # px of disparity RMS per m of range beyond depth_subpixel_knee, on top of camera.subpixel
    depth_subpixel_knee: 0.5  # m, range up to which the subpixel is camera.subpixel
    depth_subpixel_incidence: 0.0  # px of disparity RMS per unit of sec(incidence) - 1, on top of the subpixel; 0 = none
    depth_incidence_max_deg: 72.0  # deg, incidence beyond which depth_subpixel_incidence stops growing
    depth_noise_correlation_px: 0.0  # px, Gaussian correlation of the depth noise; 0 = independent pixels
    depth_static_subpixel: 0.0  # px of disparity RMS of the fixed-pattern depth error, the same every frame; 0 = none
    depth_static_correlation_px: 1.45  # px, Gaussian blur of the fixed-pattern depth error
    depth_range_correlation_px: 0.0  # px, Gaussian blur of the range-grown depth noise; 0 = the same field as the rest
    depth_static_fade_start: 0.0  # m, range from which the fixed pattern's RMS ramps to depth_static_far_subpixel
    depth_static_fade_end: 0.0  # m, range at which it reaches it; <= fade_start: no ramp
    depth_static_far_subpixel: 0.0  # px of disparity RMS of the fixed pattern beyond depth_static_fade_end
    disparity_step: 0.0  # px, disparity quantisation step; 0 = none
    hole_probability: 0.005  # probability of a lone random depth hole per pixel
    hole_cluster_rate: 0.0  # clusters of depth holes per million pixels
    hole_cluster_min_pixels: 20.0  # px, smallest hole cluster
    hole_cluster_mean_pixels: 57.0  # px, mean hole cluster area
    edge_threshold: 0.05  # m, depth step that makes a depth edge
    edge_width: 1  # pixels, band beside a depth edge that may be invalid or flying
    edge_near_side: false  # the edge band is on the near side too (else the far side only)
    edge_invalid_probability: 0.5  # probability an edge-band pixel is 0
    edge_flying_probability: 0.0  # probability an edge-band pixel takes a depth between the two sides
    edge_near_invalid_probability: -1.0  # probability a near-side edge-band pixel is 0; negative = as edge_invalid_probability
    depth_exposure: 0.00645  # s, depth global-shutter exposure (motion blur)
    color_exposure: 0.0166  # s, colour exposure per row (motion blur)
    color_readout: 0.0  # s, colour rolling shutter, top row to bottom row; 0 = global
    motion_samples: 1  # instants per exposure for moving balls; 1 = no blur
    stereo_occlusion: true  # depth 0 where the right imager cannot see (shadows, left band)
    sun_patches: 0  # sunlit felt patches (depth holes); 0 = off
    sun_radius: 0.25  # m, radius of a sunlit patch
    sun_brightness: 3.0  # colour gain of sunlit felt
    specular: 0.0  # ball highlight: specular * 255 * (n.h)^shininess DN on every channel; 0 = none
    shininess: 60.0  # Blinn-Phong exponent of the ball highlight
    ball_shadows: false  # balls shadow the felt and floor from the light (ambient only there)
    skin_bgr: [205.0, 208.0, 210.0]  # BGR 0..255, throwers' hands and forearms
    wall_bgr: [33.0, 35.0, 36.0]  # BGR 0..255, the felt walls
    distractors: 0  # objects near a ball's hue at the felt's edges, inside the volume mask; 0 = none
    distractor_size: [0.2, 0.1, 0.08]  # m, each distractor's length, width and height
    distractor_bgr: [96.0, 131.0, 156.0]  # BGR 0..255, the distractors' colour
    gain_spread: 0.0  # fraction, per-run colour gain uniform in 1 +- this
    white_balance_spread: 0.0  # fraction, per-run blue and red gains (relative to green) uniform in 1 +- this
    gain_drift: 0.0  # fraction, std dev of the colour gain's frame-to-frame drift
    white_balance_drift: 0.0  # fraction, std dev of the blue and red gains' frame-to-frame drift
    drift_time: 2.0  # s, time constant of the gain and white-balance drift
    color_time_offset: 0.0  # s, colour mid-exposure minus depth mid-exposure
    color_time_offset_spread: 0.0  # s, per-run colour-depth offset on top, uniform in +- this
    unpaired_probability: 0.0  # per frame, probability the colour image is the previous colour frame

  # camera pipeline timing: latency jitter, stalls, lost frames, timestamp errors
  timing:
    latency_jitter: 0.0  # s, std dev of a frame's latency around camera.latency
    stall_probability: 0.0  # per frame, probability the pipeline stalls
    stall_duration: 0.1  # s, mean length of a stall
    drop_probability: 0.0  # per frame, probability a burst of lost frames starts
    drop_burst_frames: 1.0  # frames, mean length of a burst of lost frames
    timestamp_bias: 0.0  # s, error of every frame's timestamp (planner unaware)
    timestamp_jitter: 0.0  # s, std dev of a frame's timestamp error

  # the simulated robot against the planner's model: servos, supply, camera pose
  model_error:
    servo_speed: 0.0  # fraction, spread of each servo's true no-load speed
    servo_acceleration: 0.0  # fraction, spread of each servo's true acceleration
    supply_voltage: 12.0  # V at the servos (datasheets at 12 V)
    backlash_deg: 0.0  # degrees, each servo's total gear play
    camera_position: 0.0  # m, std dev of the true camera position per axis
    camera_angle_deg: 0.0  # degrees, std dev of the true camera angles

  arm_warmup_moves: 8  # arm moves before the match for the kalman planner's servo learning (0: each shot starts from the datasheet)
  oracle_sight: release  # what the oracle planner knows of a thrown ball: release (its truth from release) or first_sight (from the first frame that could show it, with the camera's latency)

# transport between the vision, planner and arm processes
lcm:
  url: "udpm://239.255.76.67:7667?ttl=0"  # LCM provider URL (udpm://group:port?ttl=N; ttl=0 keeps traffic on this machine)
  frames_url: "udpm://239.255.76.68:7668?ttl=0&recv_buf_size=4194304"  # LCM provider URL of the raw RGB-D frames (GK_FRAMES), apart from the rest; recv_buf_size in bytes
  peer_timeout: 1.0  # s without a peer's message before it counts as gone
  plan_timeout: 0.5  # s without a plan before the arm goes home
