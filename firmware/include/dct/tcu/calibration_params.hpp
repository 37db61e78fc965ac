#pragma once
// THE calibration parameter table: every tunable of the TCU, declared once, PX4 style, with
// name, unit, minimum, maximum, default and source. The enum, the default block, the range
// check, docs/controller.md's table and the host serialiser all come from this list.
//
// Sources: [plant] = the plant's DefaultParams() (plant/src/param_table.cpp,
// docs/plant-model.md): the firmware must not include plant headers, so the numbers are
// copied here and a test in tests/firmware compares nothing with the plant on purpose;
// [paper], [src: ...], [typical] as defined in docs/plant-model.md; [tuned] = chosen
// on the closed-loop launches in tests/firmware (docs/controller.md says how).
//
// X(ENUM, unit, min, max, default, description)

#define DCT_TCU_CALIBRATION_PARAMS(X)                                                              \
  /* --- strategy, launch mode and driver interpretation --------------------------------- */      \
  X(kLaunchStrategy, "-", 0, 1, 1,                                                                 \
    "0 paper baseline (throttle-only coordination, open-loop pressure), 1 comfort (jerk-limited "  \
    "slip torque, S-shaped target, closed-loop pressure); any other value: Init fails, 0x08")      \
  X(kLaunchModeDefault, "-", 1, 2, 1,                                                              \
    "mode when the driver's switch says 'default': 1 ONE_CLUTCH, 2 TWO_CLUTCH [tuned]")            \
  X(kPedalLaunchThreshold, "1", 0.01, 0.5, 0.05,                                                   \
    "pedal above which a launch starts (brake released) [tuned]")                                  \
  X(kPedalReleaseThreshold, "1", 0.0, 0.4, 0.02,                                                   \
    "pedal below which a running launch aborts [tuned]")                                           \
  X(kCreepTorque_Nm, "Nm", 0, 60, 0,                                                               \
    "clutch 1 torque in ready with brake and pedal released (0 = no creep) [tuned]")               \
  /* --- fill ------------------------------------------------------------------------------ */    \
  X(kFillCurrent_A, "A", 0, 2, 1.0, "fast-fill current pulse [tuned on the plant's VFS]")          \
  X(kFillTime_s, "s", 0, 0.5, 0.025, "fast-fill pulse, 1 A for 25 ms: 90 % of the stroke [tuned]") \
  X(kKissHoldTime_s, "s", 0, 0.5, 0.06, "hold at the kiss point before slip control [tuned]")      \
  /* --- slip: engine speed target and engine speed control ------------------------------- */     \
  X(kTargetPedal0, "1", 0, 1, 0.0, "engine speed target table, pedal axis [tuned]")                \
  X(kTargetPedal1, "1", 0, 1, 0.3, "engine speed target table, pedal axis point 1")                \
  X(kTargetPedal2, "1", 0, 1, 0.5, "engine speed target table, pedal axis point 2")                \
  X(kTargetPedal3, "1", 0, 1, 1.0, "engine speed target table, pedal axis point 3")                \
  X(kTargetSpeed0_rad_s, "rad/s", 50, 700, 110, "engine speed target at kTargetPedal0")            \
  X(kTargetSpeed1_rad_s, "rad/s", 50, 700, 150, "engine speed target at kTargetPedal1")            \
  X(kTargetSpeed2_rad_s, "rad/s", 50, 700, 190, "engine speed target at kTargetPedal2")            \
  X(kTargetSpeed3_rad_s, "rad/s", 50, 700, 290, "engine speed target at kTargetPedal3")            \
  X(kTargetRate_rad_s2, "rad/s^2", 10, 5000, 120,                                                  \
    "rate limit of the engine speed target (flare build-up) [tuned]")                              \
  X(kEngineInertia_kg_m2, "kg m^2", 0.05, 5, 0.8,                                                  \
    "engine + flywheel + drum inertia, 0.4 + 0.2 + 0.2 [paper Table 1]")                           \
  X(kSpeedKp_Nm_per_rad_s, "Nm/(rad/s)", 0, 200, 4.0,                                              \
    "engine speed controller P gain (clutch torque per rad/s error) [tuned]")                      \
  X(kSpeedKi_Nm_per_rad, "Nm/rad", 0, 2000, 20.0, "engine speed controller I gain [tuned]")        \
  X(kClutchTorqueMax_Nm, "Nm", 10, 1000, 450, "upper clamp of the total clutch torque [tuned]")    \
  X(kTorqueRiseRate_Nm_s, "Nm/s", 10, 20000, 500,                                                  \
    "rise-rate limit of the total clutch torque in slip (jerk) [tuned]")                           \
  X(kTorqueRiseBuildTime_s, "s", 0.001, 1, 0.1,                                                    \
    "time for the rise rate itself to build up: an S-shaped torque rise excites less shuffle")     \
  X(kTwoClutchShare, "1", 0, 0.8, 0.4, "clutch 2 share of the torque in TWO_CLUTCH [tuned]")       \
  X(kClutch2ReleaseTime_s, "s", 0.01, 2, 0.2,                                                      \
    "clutch 2 torque ramp to zero at the start of synchronisation [tuned]")                        \
  /* --- throttle during slip ------------------------------------------------------------ */      \
  X(kIdleSpeed_rad_s, "rad/s", 40, 200, 83.776, "engine idle speed, 800 rpm [plant]")              \
  X(kStallMargin_rad_s, "rad/s", 0, 100, 15, "engine speed margin over idle kept by the throttle") \
  X(kStallGain_per_rad_s, "1/(rad/s)", 0, 1, 0.02, "throttle added per rad/s under the margin")    \
  X(kFlareBand_rad_s, "rad/s", 0, 200, 25, "engine speed over target tolerated before cutting")    \
  X(kFlareGain_per_rad_s, "1/(rad/s)", 0, 1, 0.01, "throttle cut per rad/s of flare over band")    \
  X(kLaunchThrottleMax, "1", 0.05, 1, 1.0, "throttle ceiling during the launch [tuned]")           \
  /* --- synchronisation and lock-up ------------------------------------------------------ */     \
  X(kVehicleInertia_kg_m2, "kg m^2", 0.1, 10, 0.713,                                               \
    "vehicle, wheels and gears reflected to input shaft 1: (135.1 + 0.5) / (3.78 x 3.7)^2 "        \
    "+ 0.32 / 3.78^2 + 0.0078 [plant, paper Table 1, derived]")                                    \
  X(kGear2To1Ratio, "1", 0.1, 1, 0.5767, "2nd / 1st gear ratio, 2.18 / 3.78 [plant]")              \
  X(kSyncTime_s, "s", 0.05, 3, 0.4,                                                                \
    "slip-to-zero time aimed at: sets the entry slip from the slip rate (jerk vs wear) [tuned]")   \
  X(kSyncKp_Nm_per_rad_s, "Nm/(rad/s)", 0, 200, 1.0,                                               \
    "synchronisation slip controller P gain (kept low: the slip carries driveline ringing)")       \
  X(kSyncKi_Nm_per_rad, "Nm/rad", 0, 2000, 10.0, "synchronisation slip controller I gain")         \
  X(kSyncEntrySlipMax_rad_s, "rad/s", 5, 300, 120, "largest clutch 1 slip at sync entry")          \
  X(kSyncTimeMin_s, "s", 0.05, 3, 0.25, "shortest slip-to-zero trajectory")                        \
  X(kSyncTimeMax_s, "s", 0.05, 3, 1.0, "longest slip-to-zero trajectory")                          \
  X(kLockSlip_rad_s, "rad/s", 0.1, 20, 2.0, "clutch 1 slip under which lock-up is declared")       \
  X(kLockConfirmTime_s, "s", 0, 0.2, 0.02, "time under kLockSlip before locked")                   \
  X(kHoldMargin, "1", 1, 3, 1.3, "locked: clutch torque capacity / engine torque estimate")        \
  X(kHoldOffset_Nm, "Nm", 0, 200, 40, "locked: capacity added to the margin")                      \
  X(kHoldRampRate_Nm_s, "Nm/s", 10, 20000, 800, "locked: ramp from lock-up to hold capacity")      \
  X(kHandbackRate_per_s, "1/s", 0.05, 20, 1.5, "throttle ramp toward the pedal after lock-up")     \
  X(kHandbackTolerance, "1", 0.0005, 0.1, 0.004, "throttle-pedal gap that ends the hand-back")     \
  X(kAbortRampRate_Nm_s, "Nm/s", 10, 50000, 3000, "abort: clutch torque ramp to zero")             \
  X(kSafeRampTime_s, "s", 0, 0.045, 0.034,                                                         \
    "safe state: time the clutches hold half their torque before the exhaust, for faults whose "   \
    "reaction is the ramp (0: all faults open at once); two half steps 34 ms apart leave ~58 % "   \
    "of the driveline's 8.7 Hz ringing, torque gone within 50 ms [tuned, safe_ramp_test]")         \
  /* --- actuation: clutch geometry (torque -> pressure) ----------------------------------- */    \
  X(kClutch1Surfaces, "-", 1, 24, 8, "clutch 1 friction surfaces N_s [plant]")                     \
  X(kClutch1MeanRadius_m, "m", 0.03, 0.3, 0.090, "clutch 1 mean radius R_m [plant]")               \
  X(kClutch1Mu, "1", 0.03, 0.5, 0.13,                                                              \
    "clutch 1 friction estimate: plant mu(|slip|) 0.120..0.140, 0.130 at 50 rad/s [plant]")        \
  X(kClutch1PistonArea_m2, "m^2", 1e-4, 0.05, 2.941e-3,                                            \
    "clutch 1 effective area: 3.0e-3 m^2 x pack/(pack+spring) 5e6/5.1e6 [plant]")                  \
  X(kClutch1KissPressure_Pa, "Pa", 0, 1e6, 2.0e5,                                                  \
    "clutch 1 kiss point: (450 N + 1e5 N/m x 1.5 mm) / 3.0e-3 m^2 [plant]")                        \
  X(kClutch2Surfaces, "-", 1, 24, 8, "clutch 2 friction surfaces N_s [plant]")                     \
  X(kClutch2MeanRadius_m, "m", 0.03, 0.3, 0.075, "clutch 2 mean radius R_m [plant]")               \
  X(kClutch2Mu, "1", 0.03, 0.5, 0.13, "clutch 2 friction estimate [plant, as clutch 1]")           \
  X(kClutch2PistonArea_m2, "m^2", 1e-4, 0.05, 2.941e-3, "clutch 2 effective area [plant]")         \
  X(kClutch2KissPressure_Pa, "Pa", 0, 1e6, 2.0e5, "clutch 2 kiss-point pressure [plant]")          \
  X(kPressureMax_Pa, "Pa", 1e5, 4e6, 1.8e6,                                                        \
    "clutch pressure ceiling, under the 2.0 MPa line pressure [plant]")                            \
  /* --- actuation: inverse VFS characteristic (pressure -> current), both circuits ------- */     \
  /* From the plant's steady state (dct-plant-sim --vfs-curve, DefaultParams): 0.15 A ->     */    \
  /* 59.7 kPa, 0.20 -> 165.6, 0.30 -> 385.2, 0.45 -> 719.8, 0.60 -> 1056.1, 0.75 -> 1392.1,  */    \
  /* 0.95 -> 1834.4 kPa; 0 Pa at 0.122 A extrapolated from 0.15/0.20 A [plant].              */    \
  X(kVfsPressure0_Pa, "Pa", 0, 4e6, 0, "inverse VFS table, pressure axis [plant]")                 \
  X(kVfsPressure1_Pa, "Pa", 0, 4e6, 59707, "inverse VFS table, pressure axis point 1 [plant]")     \
  X(kVfsPressure2_Pa, "Pa", 0, 4e6, 165620, "inverse VFS table, pressure axis point 2 [plant]")    \
  X(kVfsPressure3_Pa, "Pa", 0, 4e6, 385214, "inverse VFS table, pressure axis point 3 [plant]")    \
  X(kVfsPressure4_Pa, "Pa", 0, 4e6, 719787, "inverse VFS table, pressure axis point 4 [plant]")    \
  X(kVfsPressure5_Pa, "Pa", 0, 4e6, 1056074, "inverse VFS table, pressure axis point 5 [plant]")   \
  X(kVfsPressure6_Pa, "Pa", 0, 4e6, 1392065, "inverse VFS table, pressure axis point 6 [plant]")   \
  X(kVfsPressure7_Pa, "Pa", 0, 4e6, 1834353, "inverse VFS table, pressure axis point 7 [plant]")   \
  X(kVfsCurrent0_A, "A", 0, 2, 0.122, "current giving kVfsPressure0 [plant]")                      \
  X(kVfsCurrent1_A, "A", 0, 2, 0.15, "current giving kVfsPressure1 [plant]")                       \
  X(kVfsCurrent2_A, "A", 0, 2, 0.20, "current giving kVfsPressure2 [plant]")                       \
  X(kVfsCurrent3_A, "A", 0, 2, 0.30, "current giving kVfsPressure3 [plant]")                       \
  X(kVfsCurrent4_A, "A", 0, 2, 0.45, "current giving kVfsPressure4 [plant]")                       \
  X(kVfsCurrent5_A, "A", 0, 2, 0.60, "current giving kVfsPressure5 [plant]")                       \
  X(kVfsCurrent6_A, "A", 0, 2, 0.75, "current giving kVfsPressure6 [plant]")                       \
  X(kVfsCurrent7_A, "A", 0, 2, 0.95, "current giving kVfsPressure7 [plant]")                       \
  /* --- comfort strategy (LaunchStrategy 1) ------------------------------------------------ */   \
  X(kComfortTorqueRate_Nm_s, "Nm/s", 10, 5000, 250,                                                \
    "comfort: clutch torque rate limit, both ways; 1 Nm at the drum is ~0.032 m/s^2 in 1st, "      \
    "so 250 Nm/s is ~8 m/s^3 [tuned]")                                                             \
  X(kComfortTorqueJerkTime_s, "s", 0.01, 2, 0.32,                                                  \
    "comfort: time for the torque rate to build or decay by the full rate: one shuffle period "    \
    "(3.16 Hz, 0.316 s), so a rate change leaves little residual shuffle [plant modes, tuned]")    \
  X(kComfortTargetJerkTime_s, "s", 0.01, 2, 0.3,                                                   \
    "comfort: time for the engine speed target's acceleration to build or decay (S-shaped "        \
    "target: its feed-forward J_e dw*/dt changes without a step) [tuned]")                         \
  X(kComfortSyncTime_s, "s", 0.05, 3, 0.6,                                                         \
    "comfort: slip-to-zero time aimed at in synchronisation (baseline: SyncTime_s) [tuned]")       \
  X(kPressureKp, "1", 0, 5, 0.5,                                                                   \
    "comfort: 1 ms pressure loop P gain, Pa of command per Pa of error, on the inverse VFS "       \
    "table's input [tuned]")                                                                       \
  X(kPressureKi_per_s, "1/s", 0, 1000, 60,                                                         \
    "comfort: pressure loop I gain (Pa/s per Pa of error) [tuned]")                                \
  X(kPressurePlausibleError_Pa, "Pa", 10000, 2e6, 300000,                                          \
    "comfort: |target - sensor| above this for PressurePlausibleTime_s: sensor implausible, that " \
    "clutch falls back to open loop until the next Init [assumed, because far above the "          \
    "slip-phase RMS tracking error (< 12 kPa, launch_table) and under a dead sensor's error]")     \
  X(kPressurePlausibleTime_s, "s", 0.001, 1, 0.05,                                                 \
    "comfort: persistence of the implausible error before the fallback [assumed, because "         \
    "longer than the 40 ms pressure step the loop must make]")                                     \
  X(kComfortTorqueHoldTime_s, "s", 0, 5, 2.5,                                                      \
    "comfort: after lock-up the engine torque is held at its lock-up value by a 'set' request "    \
    "for this long, so the wheel torque does not fall with the part-load torque curve as the "     \
    "engine speeds up; 0 = off [tuned, launch_table]")                                             \
  X(kComfortTorqueHoldPedalMax, "1", 0, 1, 0.9,                                                    \
    "comfort: the torque hold only below this pedal [assumed, because at full pedal the driver "   \
    "asks for all the engine gives and the wide-open-throttle torque does not fall]")              \
  X(kComfortHandbackRate_per_s, "1/s", 0.05, 20, 0.3,                                              \
    "comfort: throttle ramp from the hold's throttle to the pedal after the torque hold (slow: "   \
    "the throttle gap is a wheel torque step) [tuned, launch_table]")                              \
  X(kComfortSlipTorqueCap, "1", 0.8, 2, 1.0,                                                       \
    "comfort: slip-phase clutch torque at most this times the ECU torque estimate (the "           \
    "hill-hold floor excepted), so the clutch never pulls the engine down; 2 = no cap [tuned, "    \
    "launch_table: 0.95 lengthened 30_flat_two's lock-up to 1.81 s of 1.83 allowed]")              \
  X(kComfortMicroSlip_rad_s, "rad/s", 0, 10, 2.0,                                                  \
    "comfort: the synchronisation trajectory ends at this slip (slip rate 0), which is then "      \
    "closed to zero over ComfortMicroCloseTime_s; 0 = off [tuned, launch_table: damping ratio "    \
    ">= 0.3 in 5 of 12 instead of 2]")                                                             \
  X(kComfortMicroSlipTime_s, "s", 0, 1, 0,                                                         \
    "comfort: how long the micro-slip is held before the close [tuned, launch_table: 0.1..0.2 s "  \
    "made 30_flat_two lock 1.11..1.2 x the baseline's time]")                                      \
  X(kComfortMicroCloseTime_s, "s", 0.05, 1, 0.08,                                                  \
    "comfort: slip-to-zero time of the micro-slip's close (slip and slip rate to zero "            \
    "together) [tuned, launch_table]")                                                             \
  X(kComfortShareZeroLoad, "1", 0, 2, 0.289,                                                       \
    "comfort: in TWO_CLUTCH slip, clutch 2's share is TwoClutchShare x max(0, 1 - H / (this x "    \
    "T_e)), H the hill-hold's learned holding torque, T_e the ECU estimate: 0 at this road load "  \
    "ratio; 0 = off [derived: keeps the slip phase's modelled W/KE at its flat value]")            \
  X(kComfortSlipCapBalanceTime_s, "s", 0, 2, 0.1,                                                  \
    "comfort: the slip torque cap uses max(ECU estimate, LPF(T_c + J_e dw_d/dt)), the engine's "   \
    "own balance low-passed over this time; 0 = off, else >= 0.01 s [tuned, launch_table]")
