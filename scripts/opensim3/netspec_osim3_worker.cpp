// netspec's OpenSim 3.3 worker: the paper's plant as SCONE steps it, one control step per command.
//
// Built by scripts/opensim3/build.sh against tgeijten/opensim3-scone (OpenSim 3.3 as patched for
// SCONE) on Simbody 3.5.4; run by runtime/backends/opensim.py (backend `opensim3`). It speaks the
// protocol of `python -m runtime.opensim_worker --serve` (runtime/opensim_worker.py, Session):
//
//   netspec_osim3_worker REQUEST.txt
//
// REQUEST.txt, one key per line (names hold no spaces):
//   model PATH | dt S | integrator NAME | accuracy A | stepping scone|fresh
//   coordinates N NAME... | muscles M NAME... | override MUSCLE PROPERTY VALUE | push BODY com|X Y Z
// then on stdin one byte per command and its float64 payload: R (q0, u0, activation, moving),
// A (activations), S (excitations, then each push's force x, y), Q (end); each answered by the
// readings (float64): q, qdot, per muscle (fiber velocity / lopt, fiber length / lopt, tendon
// force / Fmax), activations, fiber lengths, ground force per foot (right x, y, left x, y), the
// centre of mass (x, y) and its velocity, then the state's time and the integrator's step count.
//
// `stepping scone` is SCONE's ModelOpenSim3 with a fixed control step: one SimTK::TimeStepper for
// the whole run, each command a stepTo(t + dt) from the advanced state's time, the run continued
// from updAdvancedState() (so an error-test failure moves the control instants off the 1 ms
// grid, as SCONE's do), the controls injected by a controller that only reads held values (so,
// as in SCONE, OpenSim's controls cache keeps the previous step's values at the step's start).
// `stepping fresh` re-initializes the time stepper at every control step, as the OpenSim 4.6
// worker does.
#include <OpenSim/OpenSim.h>
#include <simbody/internal/HuntCrossleyForce.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

// the values the controller injects and the pushes apply, shared with their clones
struct Held {
    std::vector<double> controls;  // per model actuator
    std::vector<SimTK::Vec3> push_forces;
};

class HeldController : public OpenSim::Controller {
    OpenSim_DECLARE_CONCRETE_OBJECT(HeldController, OpenSim::Controller);

public:
    explicit HeldController(std::shared_ptr<Held> held = nullptr) : held_(std::move(held)) {}
    void computeControls(const SimTK::State&, SimTK::Vector& controls) const override {
        for (std::size_t i = 0; i < held_->controls.size(); ++i) controls[int(i)] += held_->controls[i];
    }

private:
    std::shared_ptr<Held> held_;
};

class Push : public OpenSim::Force {
    OpenSim_DECLARE_CONCRETE_OBJECT(Push, OpenSim::Force);

public:
    Push(std::shared_ptr<Held> held = nullptr, std::size_t index = 0, const OpenSim::Body* body = nullptr,
         SimTK::Vec3 point = SimTK::Vec3(0))
        : held_(std::move(held)), index_(index), body_(body), point_(point) {}
    void computeForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                      SimTK::Vector&) const override {
        applyForceToPoint(s, *body_, point_, held_->push_forces[index_], bodyForces);
    }

private:
    std::shared_ptr<Held> held_;
    std::size_t index_;
    const OpenSim::Body* body_;
    SimTK::Vec3 point_;
};

[[noreturn]] void fail(const std::string& msg) {
    std::cerr << "netspec_osim3_worker: " << msg << std::endl;
    std::exit(2);
}

struct Request {
    std::string model, integrator = "SemiExplicitEuler2", stepping = "scone";
    double dt = 0.001, accuracy = 1e-3;
    std::vector<std::string> coordinates, muscles;
    struct Override { std::string muscle, property; double value; };
    std::vector<Override> overrides;
    struct PushSpec { std::string body; bool com; SimTK::Vec3 point; };
    std::vector<PushSpec> pushes;
};

Request read_request(const char* path) {
    std::ifstream in(path);
    if (!in) fail(std::string("cannot read ") + path);
    Request r;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string key;
        if (!(ls >> key)) continue;
        if (key == "model") ls >> r.model;
        else if (key == "dt") ls >> r.dt;
        else if (key == "integrator") ls >> r.integrator;
        else if (key == "accuracy") ls >> r.accuracy;
        else if (key == "stepping") ls >> r.stepping;
        else if (key == "coordinates" || key == "muscles") {
            std::size_t n = 0;
            ls >> n;
            auto& v = key == "coordinates" ? r.coordinates : r.muscles;
            v.resize(n);
            for (auto& s : v) ls >> s;
        } else if (key == "override") {
            Request::Override o;
            ls >> o.muscle >> o.property >> o.value;
            r.overrides.push_back(o);
        } else if (key == "push") {
            Request::PushSpec p;
            std::string where;
            ls >> p.body >> where;
            p.com = where == "com";
            if (!p.com) {
                p.point[0] = std::stod(where);
                ls >> p.point[1] >> p.point[2];
            }
            r.pushes.push_back(p);
        } else fail("unknown request key " + key);
        if (ls.fail()) fail("malformed request line: " + line);
    }
    if (r.stepping != "scone" && r.stepping != "fresh") fail("stepping must be scone or fresh, not " + r.stepping);
    return r;
}

SimTK::Integrator* make_integrator(const std::string& name, const SimTK::MultibodySystem& sys, double dt) {
    if (name == "SemiExplicitEuler2") return new SimTK::SemiExplicitEuler2Integrator(sys);
    if (name == "RungeKuttaMerson") return new SimTK::RungeKuttaMersonIntegrator(sys);
    if (name == "RungeKutta3") return new SimTK::RungeKutta3Integrator(sys);
    if (name == "RungeKutta2") return new SimTK::RungeKutta2Integrator(sys);
    if (name == "SemiExplicitEuler") return new SimTK::SemiExplicitEulerIntegrator(sys, dt);
    fail("unknown integrator " + name);
}

// a Thelen 2003 constant by netspec's name (runtime/backends/opensim.py, MUSCLE_CONSTANTS)
double get_constant(OpenSim::Thelen2003Muscle& m, const std::string& k) {
    if (k == "maximum_pennation_angle") return m.getMaximumPennationAngle();
    if (k == "minimum_activation") return m.getMinimumActivation();
    return m.getPropertyByName(k).getValue<double>();
}

// false where OpenSim 3.3 cannot change it (its Thelen muscle fixes the maximum pennation at acos 0.1)
bool set_constant(OpenSim::Thelen2003Muscle& m, const std::string& k, double v) {
    if (k == "maximum_pennation_angle") return false;
    if (k == "minimum_activation") return m.setMinimumActivation(v);
    m.updPropertyByName(k).updValue<double>() = v;
    return true;
}

class Session {
public:
    explicit Session(const Request& req) : req_(req), held_(std::make_shared<Held>()) {
        model_ = std::make_unique<OpenSim::Model>(req.model);
        OpenSim::Set<OpenSim::Muscle>& all = model_->updMuscles();
        for (const auto& name : req.muscles) {
            auto* m = dynamic_cast<OpenSim::Thelen2003Muscle*>(&all.get(name));
            if (!m) fail("muscle " + name + " is not a Thelen2003Muscle");
            muscles_.push_back(m);
        }
        // each constant the request changes is reported, one line per property and pair of values
        std::vector<std::pair<std::string, std::vector<std::string>>> changed;
        for (const auto& o : req.overrides) {
            auto* m = dynamic_cast<OpenSim::Thelen2003Muscle*>(&all.get(o.muscle));
            double before = get_constant(*m, o.property);
            if (std::abs(before - o.value) > 1e-12 * std::max(1.0, std::abs(before))) {
                std::ostringstream key;
                key << o.property << " set to " << o.value << " (OpenSim 3.3 has " << before << ")";
                auto it = std::find_if(changed.begin(), changed.end(), [&](const auto& c) { return c.first == key.str(); });
                if (it == changed.end()) changed.push_back({key.str(), {o.muscle}});
                else it->second.push_back(o.muscle);
            }
            if (!set_constant(*m, o.property, o.value) && std::abs(before - o.value) > 1e-12)
                fail(o.muscle + "." + o.property + " cannot be set to " + std::to_string(o.value) +
                     " in OpenSim 3.3 (it has " + std::to_string(before) + ")");
        }
        for (const auto& [what, names] : changed) {
            std::cerr << "netspec_osim3_worker: " << what << " in " << names.size() << " muscles:";
            for (const auto& n : names) std::cerr << " " << n;
            std::cerr << std::endl;
        }
        const OpenSim::Set<OpenSim::Actuator>& acts = model_->getActuators();
        held_->controls.assign(acts.getSize(), 0.0);
        for (auto* m : muscles_) {
            int idx = acts.getIndex(m->getName());
            if (idx < 0) fail("muscle " + m->getName() + " is not among the model's actuators");
            act_index_.push_back(idx);
        }
        if (int(muscles_.size()) != acts.getSize()) fail("the request must name every actuator of the model");
        auto* ctrl = new HeldController(held_);
        ctrl->setName("netspec_held_controls");
        model_->addController(ctrl);
        held_->push_forces.assign(req.pushes.size(), SimTK::Vec3(0));
        for (std::size_t k = 0; k < req.pushes.size(); ++k) {
            const auto& p = req.pushes[k];
            OpenSim::Body& body = model_->updBodySet().get(p.body);
            SimTK::Vec3 point = p.point;
            if (p.com) body.getMassCenter(point);
            auto* f = new Push(held_, k, &body, point);
            f->setName("netspec_push_" + std::to_string(k));
            model_->addForce(f);
        }
        state_ = model_->initSystem();
        const OpenSim::CoordinateSet& cs = model_->getCoordinateSet();
        for (const auto& name : req.coordinates) coords_.push_back(&cs.get(name));
        const OpenSim::ForceSet& fs = model_->getForceSet();
        for (int i = 0; i < fs.getSize(); ++i)
            if (fs.get(i).getConcreteClassName() == "HuntCrossleyForce")
                contacts_.push_back(&dynamic_cast<const OpenSim::HuntCrossleyForce&>(fs.get(i)));
        for (auto* m : muscles_) {
            lopt_.push_back(m->getOptimalFiberLength());
            fmax_.push_back(m->getMaxIsometricForce());
        }
        width_ = int(readings().size());
    }

    int width() const { return width_; }
    std::size_t n_coords() const { return coords_.size(); }
    std::size_t n_muscles() const { return muscles_.size(); }
    std::size_t n_pushes() const { return req_.pushes.size(); }

    std::vector<double> reset(const double* x) {
        const std::size_t n = coords_.size();
        moving_ = x[2 * n + 1] != 0.0;
        state_ = model_->initializeState();
        for (std::size_t i = 0; i < n; ++i) {
            if (coords_[i]->getLocked(state_)) continue;
            coords_[i]->setValue(state_, x[i], false);
            coords_[i]->setSpeedValue(state_, x[n + i]);
        }
        model_->assemble(state_);
        std::vector<double> a(muscles_.size(), x[2 * n]);
        return activate(a.data());
    }

    // the activations set (and the held excitations to them), the fibers equilibrated again
    std::vector<double> activate(const double* a) {
        for (std::size_t i = 0; i < muscles_.size(); ++i) {
            muscles_[i]->setActivation(state_, a[i]);
            held_->controls[act_index_[i]] = a[i];
        }
        if (moving_) {
            model_->equilibrateMuscles(state_);
        } else {
            SimTK::Vector speeds = state_.getU();
            state_.updU() = 0.0;
            model_->equilibrateMuscles(state_);
            state_.updU() = speeds;
        }
        model_->getMultibodySystem().realize(state_, SimTK::Stage::Acceleration);
        integrator_.reset(make_integrator(req_.integrator, model_->getMultibodySystem(), req_.dt));
        integrator_->setAccuracy(req_.accuracy);
        integrator_->setMaximumStepSize(req_.dt);
        stepper_ = std::make_unique<SimTK::TimeStepper>(model_->getMultibodySystem(), *integrator_);
        stepper_->initialize(state_);
        return readings();
    }

    std::vector<double> step(const double* e) {
        for (std::size_t i = 0; i < muscles_.size(); ++i) held_->controls[act_index_[i]] = e[i];
        for (std::size_t k = 0; k < held_->push_forces.size(); ++k)
            held_->push_forces[k] = SimTK::Vec3(e[muscles_.size() + 2 * k], e[muscles_.size() + 2 * k + 1], 0.0);
        if (req_.stepping == "fresh") stepper_->initialize(state_);
        const double target = state_.getTime() + req_.dt;
        stepper_->stepTo(target);
        state_ = integrator_->updAdvancedState();
        model_->getMultibodySystem().realize(state_, SimTK::Stage::Acceleration);
        return readings();
    }

private:
    std::vector<double> readings() {
        const SimTK::State& s = state_;
        model_->getMultibodySystem().realize(s, SimTK::Stage::Acceleration);
        std::vector<double> r;
        for (auto* c : coords_) r.push_back(c->getValue(s));
        for (auto* c : coords_) r.push_back(c->getSpeedValue(s));
        for (std::size_t i = 0; i < muscles_.size(); ++i) {
            r.push_back(muscles_[i]->getFiberVelocity(s) / lopt_[i]);
            r.push_back(muscles_[i]->getFiberLength(s) / lopt_[i]);
            r.push_back(muscles_[i]->getTendonForce(s) / fmax_[i]);
        }
        for (auto* m : muscles_) r.push_back(m->getActivation(s));
        for (auto* m : muscles_) r.push_back(m->getFiberLength(s));
        double grf[4] = {0, 0, 0, 0};
        for (const auto* hc : contacts_) {
            OpenSim::Array<std::string> labels = hc->getRecordLabels();
            OpenSim::Array<double> values = hc->getRecordValues(s);
            std::vector<std::string> seen;
            for (int i = 0; i + 5 < labels.getSize(); i += 6) {
                const std::string& lab = labels.get(i);
                std::size_t a = lab.find('.'), b = lab.find('.', a + 1);
                std::string body = lab.substr(a + 1, b - a - 1);
                if (body == "ground" || std::find(seen.begin(), seen.end(), body) != seen.end()) continue;
                seen.push_back(body);
                int k = -1;
                if (body.size() > 2 && body.compare(body.size() - 2, 2, "_r") == 0) k = 0;
                if (body.size() > 2 && body.compare(body.size() - 2, 2, "_l") == 0) k = 1;
                if (k < 0) continue;
                grf[2 * k] += values.get(i);
                grf[2 * k + 1] += values.get(i + 1);
            }
        }
        r.insert(r.end(), grf, grf + 4);
        SimTK::Vec3 com = model_->calcMassCenterPosition(s), vcom = model_->calcMassCenterVelocity(s);
        r.push_back(com[0]);
        r.push_back(com[1]);
        r.push_back(vcom[0]);
        r.push_back(vcom[1]);
        r.push_back(s.getTime());
        r.push_back(integrator_ ? double(integrator_->getNumStepsTaken()) : 0.0);
        return r;
    }

    Request req_;
    std::shared_ptr<Held> held_;
    std::unique_ptr<OpenSim::Model> model_;
    SimTK::State state_;
    std::vector<OpenSim::Thelen2003Muscle*> muscles_;
    std::vector<int> act_index_;
    std::vector<const OpenSim::Coordinate*> coords_;
    std::vector<const OpenSim::HuntCrossleyForce*> contacts_;
    std::vector<double> lopt_, fmax_;
    std::unique_ptr<SimTK::Integrator> integrator_;
    std::unique_ptr<SimTK::TimeStepper> stepper_;
    bool moving_ = true;
    int width_ = 0;
};

bool read_exact(void* buf, std::size_t n) { return std::fread(buf, 1, n, stdin) == n; }

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) fail("usage: netspec_osim3_worker REQUEST.txt");
    OpenSim::Object::setSerializeAllDefaults(false);
    std::unique_ptr<Session> session;
    try {
        session = std::make_unique<Session>(read_request(argv[1]));
    } catch (const std::exception& e) {
        fail(std::string("cannot build the model: ") + e.what());
    }
    const std::size_t nq = session->n_coords(), nm = session->n_muscles(), np = session->n_pushes();
    std::printf("ready %d\n", session->width());
    std::fflush(stdout);
    std::vector<double> payload;
    for (;;) {
        char cmd = 0;
        if (!read_exact(&cmd, 1) || cmd == 'Q') return 0;
        std::size_t size = cmd == 'R' ? 2 * nq + 2 : cmd == 'A' ? nm : cmd == 'S' ? nm + 2 * np : 0;
        if (!size) fail(std::string("unknown command ") + cmd);
        payload.resize(size);
        if (!read_exact(payload.data(), 8 * size)) fail("short payload");
        std::vector<double> r;
        try {
            r = cmd == 'R' ? session->reset(payload.data())
                : cmd == 'A' ? session->activate(payload.data()) : session->step(payload.data());
        } catch (const std::exception& e) {  // OpenSim refused this state: say so, answer NaN
            std::string first(e.what());
            first = first.substr(0, first.find('\n'));
            std::cerr << "netspec_osim3_worker: command " << cmd << ": " << first << std::endl;
            r.assign(session->width(), std::nan(""));
        }
        std::fwrite(r.data(), 8, r.size(), stdout);
        std::fflush(stdout);
    }
}
