#pragma once
// The 13-body DCT driveline with two clutch hydraulic circuits (docs/plant-model.md).
// Structure, parameters and state are kept apart: PlantParams is plain data, PlantState can be
// snapshot and restored, Plant is the system that advances the state by 1 ms exchange periods.

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "dct/plant/exchange_period.hpp"
#include "dct/plant/hydraulic_circuit.hpp"
#include "dct/plant/params.hpp"
#include "dct/plant/params_toml.hpp"
#include "dct/plant/plant_io.hpp"
#include "dct/plant/result.hpp"

namespace dct::plant {

// Independent rotational coordinates (docs/plant-model.md, "State vector"). Gear 1 and gear 2
// mesh rigidly with the output shaft, so their angles are gear_ratio * angle[kOutput].
enum Body : int {
  kEngine = 0,
  kFlywheel,
  kDrum,
  kHub1,
  kHub2,
  kOutput,  // output shaft with final-drive pinion, gear 1 and gear 2 reflected onto it
  kDifferential,
  kWheelHubLeft,   // theta8: wheel hub, rim and tyre
  kWheelHubRight,  // theta9
  kVehicle,        // theta_V = x / r: the vehicle's translation as an angle at the tyre radius
  kNumBodies
};

// Friction contacts: the two clutches (drum -> hub) and the two wheel brakes (hub -> ground).
enum Contact : int { kClutch1 = 0, kClutch2, kBrakeLeft, kBrakeRight, kNumContacts };

// Driven tyres: each has a contact-patch deflection state (relaxation-length model).
inline constexpr int kNumTyres = 2;

// Energy accounts since Reset (J). Balance: engine_work = (kinetic - kinetic0) +
// (spring - spring0) + friction + damping + road_load + brake + tyre. The spring energy
// includes the tyres' stored deflection energy.
struct EnergyAccounts {
  double engine_work_J = 0.0;
  double kinetic_J = 0.0;   // now
  double kinetic0_J = 0.0;  // at Reset
  double spring_J = 0.0;    // now
  double spring0_J = 0.0;   // at Reset
  double clutch1_friction_J = 0.0;
  double clutch2_friction_J = 0.0;
  double damping_J = 0.0;
  double road_load_J = 0.0;  // rolling, aero and grade
  double brake_J = 0.0;
  double tyre_J = 0.0;  // tyre losses: contact slip and carcass damping
  // Clutch thermal model (docs/plant-model.md section 16): heat the cooling oil carried from
  // each pack to the sump since Reset; stored + cooling = friction work.
  double clutch1_cooling_J = 0.0;
  double clutch2_cooling_J = 0.0;
  // engine work minus everything it went into (J)
  double Residual_J() const {
    return engine_work_J - (kinetic_J - kinetic0_J) - (spring_J - spring0_J) - clutch1_friction_J -
           clutch2_friction_J - damping_J - road_load_J - brake_J - tyre_J;
  }
};

// The ESP's hill-hold (docs/plant-model.md section 17): off; armed (the driver's brake holds
// the car at rest on a grade); holding (the driver has lifted off, the ESP keeps the brake).
enum class HillHoldMode : std::uint8_t { kOff, kArmed, kHolding };
struct HillHoldState {
  HillHoldMode mode = HillHoldMode::kOff;
  double torque_Nm = 0.0;    // brake torque the ESP holds (total at the wheels)
  double limit_Nm = 0.0;     // what it may hold: the torque at lift-off, ramped out after the limit
  double hold_time_s = 0.0;  // since the driver's brake fell below the held torque
  double driver_Nm = 0.0;    // the driver's brake torque of the last period
};

struct PlantState {
  double time_s = 0.0;
  std::array<double, kNumBodies> angle_rad{};
  std::array<double, kNumBodies> speed_rad_s{};
  std::array<double, kNumTyres> tyre_deflection_m{};  // contact-patch deflection u, left/right
  std::array<bool, kNumContacts> locked{};
  std::array<std::int8_t, kNumContacts> slip_direction{};  // +1/-1 while slipping at 0 slip
  std::array<HydraulicState, 2> hydraulics{};
  double throttle_position = 0.0;  // actual, 0..1
  double governor_integral = 0.0;  // idle governor integrator (throttle)
  // Accumulated energy (J) and counters
  double engine_work_J = 0.0, damping_J = 0.0, road_load_J = 0.0, tyre_J = 0.0;
  std::array<double, kNumContacts> friction_J{};
  double kinetic0_J = 0.0, spring0_J = 0.0;
  std::array<std::uint32_t, 2> lock_events{};
  std::array<std::uint32_t, 2> breakaway_events{};
  std::uint64_t rng_state = 0;
  std::array<double, 2> clutch_temperature_C{};  // lumped thermal model, per clutch
  std::array<double, 2> cooling_heat_J{};        // heat the cooling oil carried away, per clutch
  double vehicle_accel_m_s2 = 0.0;
  double jerk_m_s3 = 0.0;
  std::uint64_t tick = 0;  // exchange periods since Reset
  // Set by Reset: the first Advance starts from the rest equilibrium of its inputs (grade,
  // brake), so a launch on a grade starts with the tyres and shafts pre-loaded.
  bool start_at_rest = false;
  // Engine ECU: net torque targets of the spark path over the last ticks (delay line, index
  // tick % (delay + 1)); +infinity: no intervention, no cut.
  static constexpr std::size_t kMaxSparkDelayTicks = 50;
  std::array<double, kMaxSparkDelayTicks + 1> spark_target_Nm{};
  HillHoldState hill_hold;
};

class Plant {
 public:
  // Aborts with the Validate() message if `params` is invalid: validate (or use Create) first.
  explicit Plant(const PlantParams& params);
  static Result<Plant> Create(const PlantParams& params);

  // Engine idling at idle speed, vehicle at rest, clutches open, hydraulics empty. The first
  // Advance after Reset starts from the braked equilibrium of its inputs: if its brake torque
  // holds the car on its grade, the tyres carry the grade force from the first sub-step.
  void Reset();
  // One 1 ms exchange period; inputs held over it. Non-finite or out-of-range inputs are
  // clamped (and flagged in outputs().input_clamped); no NaN leaves the plant.
  const PlantOutputs& Advance(const PlantInputs& in);
  const PlantOutputs& outputs() const { return out_; }
  EnergyAccounts energy() const;
  PlantState state() const { return s_; }
  void set_state(const PlantState& s);
  // The parameters as given; the plant runs with EffectiveParams() of them.
  const PlantParams& params() const { return given_; }

 private:
  using Vec = Eigen::Matrix<double, kNumBodies, 1>;
  using ContactVec = Eigen::Matrix<double, kNumContacts, 1>;
  using TyreVec = Eigen::Matrix<double, kNumTyres, 1>;
  using Mat4 = Eigen::Matrix<double, kNumContacts, kNumContacts>;
  enum Power : int {
    kPowerEngine = 0,
    kPowerDamping,
    kPowerRoad,
    kPowerTyre,
    kPowerFriction,
    kNumPowers = kPowerFriction + kNumContacts
  };
  // Brush-model constants of one driven tyre (section 5 of docs/plant-model.md).
  struct TyreModel {
    double peak_force_N = 0.0;           // mu F_z
    double slip_stiffness_N = 0.0;       // C_x
    double theta = 0.0;                  // C_x / (3 mu F_z)
    double relaxation_m = 0.0;           // sigma = C_x r^2 / K8
    double carcass_damping_N_s_m = 0.0;  // c_k8 / r^2
  };
  // Quantities frozen over one mechanical sub-step.
  struct Ctx {
    double throttle = 0.0;
    double spark_Nm = 0.0;  // spark-cut command in force (delivered up to its limit)
    double grade_sin = 0.0, grade_cos = 1.0;
    double supply_Pa = 0.0;
    std::array<double, kNumContacts> capacity{};         // N_s R_m F (clutch), T_b / 2 (brake)
    std::array<double, kNumContacts> static_capacity{};  // holding limit (Nm)
    std::array<const Curve*, kNumContacts> mu{};         // nullptr: constant (brake)
    std::array<double, kNumContacts> dir{};              // slip direction while slipping
    unsigned mask = 0;                                   // locked contacts
  };
  struct Spring {
    int i;
    double gi;
    int j;
    double gj;
    double k;
    double c;
  };
  static constexpr int kNumSprings = 7;
  static constexpr std::size_t kShaft1Spring = 2;  // springs_[2], [3]: Kc1, Kc2

  void BuildStructure();
  void GovernorAndSupply(const PlantInputs& in);
  void TorqueIntervention(const PlantInputs& in, double driver_command);
  void MechStep(const PlantInputs& in, double h);
  void SetInputsAt(Ctx& c, double throttle, const std::array<double, 2>& pressure) const;
  Ctx MakeCtx(const PlantInputs& in) const;
  void Derivative(const Eigen::Ref<const Vec>& q, const Eigen::Ref<const Vec>& w, const TyreVec& u,
                  const Ctx& c, Vec& a, TyreVec& du, std::array<double, kNumPowers>& power,
                  std::array<double, kNumContacts>& torque) const;
  void TyreForces(const Eigen::Ref<const Vec>& w, const TyreVec& u, Vec& f, TyreVec& du,
                  double& power) const;
  void StartAtRest(const PlantInputs& in);
  double HillHold(const PlantInputs& in);
  std::array<double, kNumContacts> ContactTorques(const Ctx& c) const;
  double ContactSlip(int k) const;
  void SetLocked(Ctx& c, int k, bool locked);
  void DecideModes(Ctx& c);
  void TryLock(Ctx& c, int k);
  void DetectLocks(Ctx& c);
  void ProjectLocked(unsigned mask, int charged);
  double KineticEnergy() const;
  double SpringEnergy() const;
  double VehicleSpeed() const;
  double SupplyPressure_Pa() const;
  void UpdateOutputs(const PlantInputs& in, bool clamped, double governor);

  void HeatClutches(double friction1_before_J, double friction2_before_J);

  PlantParams p_;      // effective: the variation folded in (EffectiveParams)
  PlantParams given_;  // as given to the constructor
  PlantState s_;
  PlantOutputs out_;
  std::array<HydraulicCircuit, 2> circuits_;
  double governor_ = 0.0;                                  // idle governor throttle this period
  double throttle_cmd_ = 0.0;                              // ECU throttle command this period
  double throttle_gain_ = 0.0, throttle_gain_half_ = 0.0;  // 1 - exp(-h / tau) at h, h/2
  double spark_cmd_ = 0.0;      // spark-cut command in force this period (after the delay), Nm
  double torque_target_ = 0.0;  // ECU net torque target this period (intervention), Nm
  // Structure, built once from the parameters
  Vec inertia_ = Vec::Ones();
  Vec inv_inertia_ = Vec::Ones();
  std::array<Spring, kNumSprings> springs_{};
  TyreModel tyre_;
  Eigen::Matrix<double, kNumBodies, kNumContacts> g_;  // slip = g^T w
  // inverse of W_LL = G_L^T M^-1 G_L for every locked set (zero outside the set)
  std::array<Mat4, 1 << kNumContacts> w_inv_{};
};

}  // namespace dct::plant
