#include "gyrocosim/model/plant.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "gyrocosim/model/earth.hpp"

// Method: Adams-Moulton with fixed-point (functional) iteration. The closed loop is not
// stiff: its fastest mode decays at sigma K / Xi ~ 0.14 1/s and the law's gain K/H ~ 3.6 1/s
// is the largest rate a Jacobian could show, both far below 1/dt; so a non-stiff method with
// no Jacobian, no matrix and no linear solve per step is the cheap and accurate choice
// (BDF + Newton would only add matrix work).

namespace gyrocosim::model {
namespace {

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by SUNDIALS
  std::string result = name != nullptr ? name : "unknown flag";
  std::free(name);
  return result;
}

// Every CVode* call goes through this: a negative return code is an error.
void check_cvode(int flag, const char* function, const std::string& detail = {}) {
  if (flag >= 0) return;
  std::ostringstream msg;
  msg << "CVODE: " << function << " failed with " << flag_name(flag) << " (" << flag << ")";
  if (!detail.empty()) msg << ": " << detail;
  throw std::runtime_error(msg.str());
}

template <class T>
T check_created(T object, const char* function) {
  if (object == nullptr) throw std::runtime_error(std::string("SUNDIALS: ") + function + " returned NULL");
  return object;
}

struct ContextFree {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct NonlinearSolverFree {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeFree {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree>;
using NonlinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverFree>;
using CvodePtr = std::unique_ptr<void, CvodeFree>;

ContextPtr make_context() {
  SUNContext ctx = nullptr;
  const int flag = SUNContext_Create(nullptr, &ctx);
  if (flag != 0 || ctx == nullptr) {
    throw std::runtime_error("SUNDIALS: SUNContext_Create failed with code " + std::to_string(flag));
  }
  return ContextPtr(ctx);
}

void validate(const GyroParams& gyro, const EarthParams& earth, const GyroAngles& initial,
              const SolverConfig& solver) {
  std::ostringstream bad;
  if (!(std::isfinite(initial.alpha) && std::isfinite(initial.beta) && std::isfinite(initial.gamma) &&
        std::isfinite(initial.delta))) {
    bad << "initial angles (" << initial.alpha << ", " << initial.beta << ", " << initial.gamma << ", "
        << initial.delta << ") must be finite; ";
  }
  if (!(std::isfinite(gyro.B) && gyro.B > 0.0)) bad << "gyro B = " << gyro.B << " must be finite and > 0; ";
  if (!std::isfinite(gyro.epsilon)) bad << "gyro epsilon = " << gyro.epsilon << " must be finite; ";
  if (!std::isfinite(gyro.kappa)) bad << "gyro kappa = " << gyro.kappa << " must be finite; ";
  if (!(std::isfinite(earth.rotation_rate))) bad << "earth U = " << earth.rotation_rate << " must be finite; ";
  if (!(std::isfinite(earth.radius) && earth.radius > 0.0)) bad << "earth R = " << earth.radius << " must be finite and > 0; ";
  if (!(std::isfinite(solver.rtol) && solver.rtol > 0.0)) bad << "solver rtol = " << solver.rtol << " must be finite and > 0; ";
  if (!(std::isfinite(solver.atol) && solver.atol > 0.0)) bad << "solver atol = " << solver.atol << " must be finite and > 0; ";
  if (solver.max_steps <= 0) bad << "solver max_steps = " << solver.max_steps << " must be > 0; ";
  if (!(std::isfinite(solver.initial_step) && solver.initial_step >= 0.0)) {
    bad << "solver initial_step = " << solver.initial_step << " must be finite and >= 0 (0: CVODE's estimate); ";
  }
  const std::string problems = bad.str();
  if (!problems.empty()) throw std::invalid_argument("make_plant: " + problems);
}

class CvodePlant final : public Plant {
 public:
  CvodePlant(GyroModel model, const GyroParams& gyro, const EarthParams& earth,
             const GyroAngles& initial, const SolverConfig& solver)
      : model_(model),
        gyro_(gyro),
        earth_(earth),
        state_(initial),
        size_(model == GyroModel::two_rotor ? 5 : 3),
        context_(make_context()),
        y_(check_created(N_VNew_Serial(size_, context_.get()), "N_VNew_Serial")),
        y_data_(N_VGetArrayPointer(y_.get())) {
    if (model_ == GyroModel::single_rotor) state_.gamma = state_.delta = 0.0;
    load_state(0.0);
    mem_.reset(check_created(CVodeCreate(CV_ADAMS, context_.get()), "CVodeCreate"));
    void* mem = mem_.get();
    check_cvode(CVodeSetErrHandlerFn(mem, &CvodePlant::on_cvode_message, this), "CVodeSetErrHandlerFn");
    check_cvode(CVodeInit(mem, &CvodePlant::rhs, 0.0, y_.get()), "CVodeInit");
    check_cvode(CVodeSStolerances(mem, solver.rtol, solver.atol), "CVodeSStolerances");
    check_cvode(CVodeSetUserData(mem, this), "CVodeSetUserData");
    check_cvode(CVodeSetMaxNumSteps(mem, solver.max_steps), "CVodeSetMaxNumSteps");
    check_cvode(CVodeSetInitStep(mem, solver.initial_step), "CVodeSetInitStep");  // kept by CVodeReInit
    solver_.reset(check_created(SUNNonlinSol_FixedPoint(y_.get(), 0, context_.get()), "SUNNonlinSol_FixedPoint"));
    check_cvode(CVodeSetNonlinearSolver(mem, solver_.get()), "CVodeSetNonlinearSolver");
  }
  CvodePlant(const CvodePlant&) = delete;  // CVODE holds `this` as user data
  CvodePlant& operator=(const CvodePlant&) = delete;

  const GyroAngles& state() const override { return state_; }

  void advance(const VehicleState& motion, const Torques& torques, double dt) override {
    if (!(std::isfinite(dt) && dt > 0.0)) {
      throw std::invalid_argument("Plant::advance: dt = " + std::to_string(dt) + " must be finite and > 0");
    }
    held_torques_ = torques;
    held_vn_ = motion.vn;
    held_ve_ = motion.ve;
    rhs_error_ = nullptr;
    last_message_.clear();
    load_state(motion.lat);
    void* mem = mem_.get();
    check_cvode(CVodeReInit(mem, 0.0, y_.get()), "CVodeReInit");
    check_cvode(CVodeSetStopTime(mem, dt), "CVodeSetStopTime");
    double t_reached = 0.0;
    const int flag = CVode(mem, dt, y_.get(), &t_reached, CV_NORMAL);
    if (rhs_error_) std::rethrow_exception(rhs_error_);  // says more than CVODE's flag
    check_cvode(flag, "CVode", last_message_);
    if (t_reached != dt) {
      throw std::runtime_error("CVODE: CVode returned at t = " + std::to_string(t_reached) +
                               " instead of the stop time " + std::to_string(dt));
    }
    for (sunindextype i = 0; i < size_; ++i) {
      if (!std::isfinite(y_data_[i])) throw SingularityError("Plant::advance: the state became non-finite");
    }
    store_state();
  }

 private:
  void load_state(double lat) {
    double* y = y_data_;
    if (model_ == GyroModel::two_rotor) {
      y[0] = state_.alpha;
      y[1] = state_.beta;
      y[2] = state_.gamma;
      y[3] = state_.delta;
      y[4] = lat;
    } else {
      y[0] = state_.alpha;
      y[1] = state_.beta;
      y[2] = lat;
    }
  }

  void store_state() {
    const double* y = y_data_;
    state_.alpha = y[0];
    state_.beta = y[1];
    if (model_ == GyroModel::two_rotor) {
      state_.gamma = y[2];
      state_.delta = y[3];
    }
  }

  void evaluate(const double* y, double* ydot) const {
    if (model_ == GyroModel::two_rotor) {
      const GyroAngles x{y[0], y[1], y[2], y[3]};
      const GyroRates r = two_rotor_rates(gyro_, earth_, x, y[4], held_vn_, held_ve_, held_torques_, guard_);
      ydot[0] = r.alpha;
      ydot[1] = r.beta;
      ydot[2] = r.gamma;
      ydot[3] = r.delta;
      ydot[4] = lat_rate(earth_, held_vn_);
    } else {
      const GyroAngles x{y[0], y[1], 0.0, 0.0};
      const GyroRates r = single_rotor_rates(gyro_, earth_, x, y[2], held_vn_, held_ve_, held_torques_, guard_);
      ydot[0] = r.alpha;
      ydot[1] = r.beta;
      ydot[2] = lat_rate(earth_, held_vn_);
    }
  }

  // Exceptions must not cross CVODE's C frames: keep the first one and report failure.
  // Any failure (a guard of (1.1), a non-finite input) ends the step: the guards sit 1e-6 from
  // the singular sets, and retrying with smaller steps would only creep towards the singular
  // time until max_steps. SUNDIALS 6.4's fixed-point solver turns an unrecoverable (-1)
  // right-hand side into a recoverable convergence failure, so the failure is made sticky:
  // every later call fails at once and CVODE gives up after its few retries.
  static int rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodePlant*>(user);
    if (self->rhs_error_) return -1;
    try {
      self->evaluate(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      return 0;
    } catch (...) {
      self->rhs_error_ = std::current_exception();
      return -1;
    }
  }

  // Keep CVODE quiet on stderr; the last message goes into the exception instead.
  static void on_cvode_message(int /*code*/, const char* module, const char* function, char* msg,
                               void* user) {
    auto* self = static_cast<CvodePlant*>(user);
    self->last_message_ = std::string(module) + "::" + function + ": " + msg;
  }

  GyroModel model_;
  GyroParams gyro_;
  EarthParams earth_;
  SingularityGuard guard_;
  GyroAngles state_;
  Torques held_torques_;
  double held_vn_ = 0.0;
  double held_ve_ = 0.0;
  std::exception_ptr rhs_error_;
  std::string last_message_;
  sunindextype size_;
  // Declared in creation order; destroyed in reverse (CVODE memory before what it uses).
  ContextPtr context_;
  VectorPtr y_;
  double* y_data_;
  NonlinearSolverPtr solver_;
  CvodePtr mem_;
};

}  // namespace

std::unique_ptr<Plant> make_plant(GyroModel model, const GyroParams& gyro, const EarthParams& earth,
                                  const GyroAngles& initial, const SolverConfig& solver) {
  validate(gyro, earth, initial, solver);
  return std::make_unique<CvodePlant>(model, gyro, earth, initial, solver);
}

}  // namespace gyrocosim::model
