#include "thorlx/embed/leg_instance.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "thorlx/forces/host_loads.h"
#include "thorlx/host_knee_mount.h"
#include "thorlx/simulation.h"
#include "sim/reading_filters.h"

namespace thorlx::embed {

using namespace SimTK;

namespace {

// Times closer than this are the same time (a host's k * 10 us and the output
// grid's i * 100 us differ by round-off).
constexpr double kTimeEps = 1e-12;
// Largest recording an embedded leg keeps (samples x channels x 8 bytes), as for thorlx::simulate.
constexpr double kMaxRecordingBytes = 2e9;

std::string num(double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
}

void requireFinite(const char* fn, const char* what, double v) {
    if (!std::isfinite(v)) throw EmbedError(EmbedError::InvalidArgument, std::string(fn) + ": " + what + " is not finite (" + num(v) + ")");
}

template <int N>
void requireFinite(const char* fn, const char* what, const Vec<N>& v) {
    for (int k = 0; k < N; ++k)
        if (!std::isfinite(v[k]))
            throw EmbedError(EmbedError::InvalidArgument,
                             std::string(fn) + ": " + what + "[" + std::to_string(k) + "] is not finite (" + num(v[k]) + ")");
}

}  // namespace

std::string LegInstance::Options::validate() const {
    const std::string s = solver.validate();
    if (!s.empty()) return s;
    if (!(leg_step >= 0) || !std::isfinite(leg_step)) return "leg_step: must be >= 0 s and finite, got " + num(leg_step);
    if (!(output_rate >= 0) || !(output_rate <= kMaxOutputRate))
        return "output_rate: must lie in [0, " + num(kMaxOutputRate) + "] Hz (SAE J211 channels are sampled at up to about "
               "100 kHz), got " + num(output_rate);
    return "";
}

struct LegInstance::Impl {
    enum class Mode { None, CoSimulation, Derivative };

    std::unique_ptr<Leg> leg;
    Options options;
    std::vector<ChannelSpec> channels;
    Leg::Sampler channel_sampler, energy_sampler;
    std::vector<std::string> quantity_names;
    mutable std::vector<std::unique_ptr<Leg::Sampler>> quantity_samplers;
    std::unique_ptr<Integrator> integ;
    Mode mode = Mode::None;
    std::string failure;  // non-empty once an integration failed

    std::vector<std::string> link_names;
    std::vector<MobilizedBodyIndex> link_body;
    std::vector<Transform> X_BL;

    // Inputs set by the host, applied where the leg next integrates.
    bool knee_pending = false;
    double knee_t = 0;
    Vec6 knee_q{0}, knee_qdot{0};
    bool loads_pending = false;
    std::vector<HostLoads::Load> loads;  // one per link
    std::vector<char> load_active;

    // Recording at the output rate, through the model's reading filters as thorlx::simulate
    // records (an instrument's lag, a plugin's saturation: sim/reading_filters.h).
    ChannelSet recorded;
    double dt_out = 0;
    long next_sample = 0;
    std::vector<double> row;
    std::vector<std::string> channel_quantities;
    sim::ReadingFilters reading;

    // Output cache: the knee reaction is computed once per state.
    long version = 0;
    mutable long wrench_version = -1;
    mutable SpatialVec wrench{Vec3(0), Vec3(0)};

    const MultibodySystem& system() const { return leg->getSystem(); }
    const State& state() const { return integ->getState(); }
    State& updState() { return integ->updAdvancedState(); }

    void requireUsable(const char* fn) const {
        if (!failure.empty())
            throw EmbedError(EmbedError::WrongOrder, std::string(fn) + ": the leg failed earlier and cannot go on (" + failure + ")");
    }
    void requireLink(const char* fn, int link) const {
        if (link < 0 || link >= int(link_names.size()))
            throw EmbedError(EmbedError::InvalidArgument, std::string(fn) + ": link index " + std::to_string(link) +
                                                              " is out of range [0, " + std::to_string(link_names.size()) + ")");
    }

    // Writes pending inputs into s (at s's time); true when anything changed. t_end: where
    // this integration ends (a knee target within round-off of it ends its segment there).
    bool applyInputs(State& s, double t_end = NaN) {
        bool changed = false, jump = false;
        double energy_before = 0;
        if (knee_pending) {
            const HostKneeMount& mount = *leg->getHostKneeMount();
            const double t = s.getTime();
            Vec6 q0, r0;
            HostKneeMount::evaluate(mount.getSegment(s), t, &q0, &r0, nullptr);
            const Vec6 q1 = HostKneeMount::unwrapNear(knee_q, q0);
            if (std::abs(knee_t - t_end) <= kTimeEps) knee_t = t_end;
            HostKneeMount::Segment seg;
            if (knee_t > t + kTimeEps) {
                seg.t0 = t;
                seg.q0 = q0;
                seg.qdot0 = r0;
                seg.t1 = knee_t;
                seg.q1 = q1;
                seg.qdot1 = knee_qdot;
            } else {  // a target at or before now: the knee jumps there
                seg.t0 = seg.t1 = t;
                seg.q0 = seg.q1 = q1 + knee_qdot * (t - knee_t);
                seg.qdot0 = seg.qdot1 = knee_qdot;
                jump = true;
            }
            if (jump) {  // the mount's impulse does work outside the integration
                system().realize(s, Stage::Velocity);
                energy_before = system().calcKineticEnergy(s) + system().calcPotentialEnergy(s);
            }
            mount.setSegment(s, seg);
            knee_pending = false;
            changed = true;
        }
        if (loads_pending) {
            std::vector<HostLoads::Load> active;
            for (std::size_t i = 0; i < loads.size(); ++i)
                if (load_active[i]) active.push_back(loads[i]);
            leg->getHostLoads()->setLoads(s, active);
            loads_pending = false;
            changed = true;
        }
        if (jump) {  // a new segment that starts where the old one stands changes no q or u: no prescribe
            system().prescribe(s);
            system().realize(s, Stage::Velocity);
            leg->addExternalWork(s, system().calcKineticEnergy(s) + system().calcPotentialEnergy(s) - energy_before);
        }
        if (changed) ++version;
        return changed;
    }

    void integrateTo(double t) {
        try {
            Integrator::SuccessfulStepStatus st;
            const long steps0 = long(integ->getNumStepsTaken());
            const auto wall0 = std::chrono::steady_clock::now();
            do {
                st = integ->stepTo(t, Infinity);
                // The work budget of one advance (solver.max_steps, solver.wall_limit).
                const long steps = long(integ->getNumStepsTaken()) - steps0;
                if (options.solver.max_steps > 0 && steps > options.solver.max_steps)
                    throw Error("work budget exceeded: more than solver.max_steps = " + std::to_string(options.solver.max_steps) +
                                " steps, reached t = " + num(integ->getTime()) + " s");
                if (options.solver.wall_limit > 0 &&
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() > options.solver.wall_limit)
                    throw Error("work budget exceeded: more than solver.wall_limit = " + num(options.solver.wall_limit) +
                                " s of wall time, reached t = " + num(integ->getTime()) + " s");
            } while (st != Integrator::ReachedReportTime && st != Integrator::EndOfSimulation && integ->getTime() < t);
            if (integ->getTime() < t - kTimeEps)
                throw Error("the integrator ended the simulation early at t = " + num(integ->getTime()) + " s");
        } catch (const std::exception& e) {
            failure = "integration with " + options.solver.integrator + " failed before t = " + num(t) + " s: " + e.what();
            ++version;
            throw EmbedError(EmbedError::Solver,
                             "advanceTo: " + failure +
                                 " -- a stiff contact or a violent input at loose accuracy does this: tighten the "
                                 "accuracy or set a smaller fixed step");
        }
        ++version;
    }

    void recordSample(long i) {
        const State& s = state();
        system().realize(s, Stage::Acceleration);
        channel_sampler.sample(s, row.data());
        reading.apply(s.getTime(), row.data());
        for (std::size_t k = 0; k < channels.size(); ++k) {
            if (!std::isfinite(row[k])) {
                failure = "channel " + channels[k].iso_code + " (" + channels[k].quantity + ") became non-finite at t = " +
                          num(s.getTime()) + " s";
                throw EmbedError(EmbedError::Solver, "advanceTo: " + failure);
            }
            recorded.channels[k].values.push_back(row[k]);
        }
        next_sample = i + 1;
    }

    void realize(Stage g) const { system().realize(state(), g); }
};

LegInstance::LegInstance(ModelDescription model, LegConfiguration config, const ChannelTable& table, Options options)
    : impl_(new Impl) {
    Impl& m = *impl_;
    const std::string why = options.validate();
    if (!why.empty()) throw EmbedError(EmbedError::InvalidArgument, "LegInstance: " + why);
    m.options = options;
    config.host_loads = true;
    m.leg.reset(new Leg(std::move(model), std::move(config)));
    const Leg& leg = *m.leg;

    std::vector<std::string> quantities;
    for (const ChannelSpec& c : table.forSide(leg.getModel().side))
        if (leg.hasQuantity(c.quantity)) {
            m.channels.push_back(c);
            quantities.push_back(c.quantity);
        }
    m.channel_sampler = leg.makeSampler(quantities);
    m.channel_quantities = quantities;
    if (options.output_rate > 0) {
        m.reading = sim::ReadingFilters(leg, quantities, 1.0 / options.output_rate);
    } else if (!sim::ReadingFilters(leg, quantities, 1e-4).empty()) {
        throw EmbedError(EmbedError::InvalidArgument,
                         "LegInstance: the model has reading effects (an instrument's lag or filter: sensor_dynamics, a plugin's "
                         "reading) that act on the recorded channels at the output rate; set output_rate > 0");
    }
    m.energy_sampler = leg.makeSampler(
        {"energy.kinetic", "energy.stored", "energy.dissipated", "energy.external_work", "energy.balance_error"});
    m.quantity_names = leg.getQuantityNames();
    m.quantity_samplers.resize(m.quantity_names.size());
    m.row.resize(m.channels.size());

    for (const LinkDescription& l : leg.getModel().links)
        if (leg.hasLink(l.name)) {
            Transform X_BL;
            const MobilizedBody& b = leg.getBodyOfLink(l.name, &X_BL);
            m.link_names.push_back(l.name);
            m.link_body.push_back(b.getMobilizedBodyIndex());
            m.X_BL.push_back(X_BL);
        }
    m.loads.resize(m.link_names.size());
    m.load_active.assign(m.link_names.size(), 0);

    // The integrator as thorlx-sim sets it up: exact stops at report times (no
    // interpolation), an adaptive step no longer than the output interval.
    m.integ = makeIntegrator(leg.getSystem(), options.solver);
    m.integ->setAllowInterpolation(false);
    if (options.output_rate > 0) m.dt_out = 1.0 / options.output_rate;
    if (options.solver.fixed_step == 0 && options.solver.max_step == 0 && m.dt_out > 0)
        m.integ->setMaximumStepSize(m.dt_out);
    m.integ->initialize(leg.getInitialState());

    m.recorded.t0 = 0;
    m.recorded.dt = m.dt_out > 0 ? m.dt_out : 1.0;
    for (const ChannelSpec& c : m.channels) m.recorded.channels.push_back({c.iso_code, c.name, c.unit, c.frame, c.cfc, {}});
    if (m.dt_out > 0) {
        m.system().realize(m.state(), Stage::Velocity);
        m.recordSample(0);
    }
}

std::unique_ptr<LegInstance> LegInstance::fromScenario(const Scenario& sc, const ChannelTable& table) {
    Options o;
    o.solver = sc.solver;
    o.output_rate = sc.output_rate;
    std::unique_ptr<LegInstance> inst;
    try {
        inst.reset(new LegInstance(readModelFile(sc.model_file), sc.leg, table, o));
    } catch (const EmbedError&) {
        throw;
    } catch (const Error& e) {
        throw Error("scenario " + sc.file + ": " + e.what());
    }
    inst->impl_->recorded.test_name = sc.name;
    return inst;
}

LegInstance::~LegInstance() = default;

const Leg& LegInstance::getLeg() const { return *impl_->leg; }
const LegInstance::Options& LegInstance::getOptions() const { return impl_->options; }

// ---- links and sites ------------------------------------------------------------------

const std::vector<std::string>& LegInstance::getLinkNames() const { return impl_->link_names; }

int LegInstance::findLink(const std::string& link) const {
    const auto& n = impl_->link_names;
    for (std::size_t i = 0; i < n.size(); ++i)
        if (n[i] == link) return int(i);
    std::string list;
    for (const auto& s : n) list += (list.empty() ? "" : ", ") + s;
    throw EmbedError(EmbedError::NotFound, "findLink: no link '" + link + "' in this leg (its links: " + list + ")");
}

int LegInstance::findSite(const std::string& site, Vec3& p_L) const {
    for (const Site& s : impl_->leg->getModel().sites)
        if (s.name == site) {
            if (!impl_->leg->hasLink(s.link))
                throw EmbedError(EmbedError::NotFound, "findSite: site '" + site + "' is on link '" + s.link +
                                                           "', which this leg does not have (removed by an option)");
            p_L = s.p_LS;
            return findLink(s.link);
        }
    std::string list;
    for (const Site& s : impl_->leg->getModel().sites) list += (list.empty() ? "" : ", ") + s.name;
    throw EmbedError(EmbedError::NotFound, "findSite: no site '" + site + "' in the model (its sites: " + list + ")");
}

// ---- inputs ---------------------------------------------------------------------------

bool LegInstance::hasHostKneeMount() const { return impl_->leg->getHostKneeMount() != nullptr; }

void LegInstance::setKneeTarget(double t, const Transform& X_GK, const Vec3& w_GK, const Vec3& v_GK) {
    Impl& m = *impl_;
    const char* fn = "setKneeTarget";
    if (!hasHostKneeMount())
        throw EmbedError(EmbedError::WrongOrder,
                         "setKneeTarget: the knee is not on a host's mount: build the leg with "
                         "LegConfiguration::host_knee_mount (C: thorlx_set_knee_mount(leg, THORLX_KNEE_HOST) before thorlx_init_leg)");
    requireFinite(fn, "time", t);
    requireFinite(fn, "position", X_GK.p());
    const Mat33& R = X_GK.R().asMat33();
    for (int r = 0; r < 3; ++r) requireFinite(fn, "rotation row", Vec3(R(r, 0), R(r, 1), R(r, 2)));
    requireFinite(fn, "angular velocity", w_GK);
    requireFinite(fn, "velocity", v_GK);
    Vec6 q;
    try {
        q = HostKneeMount::coordinatesOf(X_GK);
    } catch (const Error& e) {
        throw EmbedError(EmbedError::InvalidArgument, std::string(fn) + ": " + e.what());
    }
    m.knee_t = t;
    m.knee_q = q;
    m.knee_qdot = HostKneeMount::ratesOf(q, w_GK, v_GK);
    m.knee_pending = true;
    if (m.mode != Impl::Mode::Derivative && m.failure.empty() && t <= m.integ->getTime() + kTimeEps) {
        // A target for now (or the past) takes effect at once: the knee jumps there. Before the
        // first step this is the initial knee motion, so the t = 0 sample is taken again.
        const bool at_start = m.integ->getTime() == 0 && m.dt_out > 0 && m.next_sample == 1;
        m.applyInputs(m.updState());
        m.integ->reinitialize(Stage::Time, false);
        if (at_start) {
            for (Channel& c : m.recorded.channels) c.values.clear();
            m.reading = sim::ReadingFilters(*m.leg, m.channel_quantities, m.dt_out);  // the record starts again
            m.recordSample(0);
        }
    }
}

void LegInstance::setLinkLoad(int link, const Vec3& p_L, const Vec3& force_G, const Vec3& moment_G) {
    Impl& m = *impl_;
    const char* fn = "setLinkLoad";
    m.requireLink(fn, link);
    requireFinite(fn, "point", p_L);
    requireFinite(fn, "force", force_G);
    requireFinite(fn, "moment", moment_G);
    HostLoads::Load& l = m.loads[link];
    l.body = m.link_body[link];
    l.station_B = m.X_BL[link] * p_L;
    l.force_G = force_G;
    l.moment_G = moment_G;
    m.load_active[link] = 1;
    m.loads_pending = true;
}

void LegInstance::clearLoads() {
    std::fill(impl_->load_active.begin(), impl_->load_active.end(), 0);
    impl_->loads_pending = true;
}

// ---- co-simulation --------------------------------------------------------------------

void LegInstance::advanceTo(double t) {
    Impl& m = *impl_;
    const char* fn = "advanceTo";
    m.requireUsable(fn);
    if (m.mode == Impl::Mode::Derivative)
        throw EmbedError(EmbedError::WrongOrder, "advanceTo: this leg is in derivative mode (setState was called): the "
                                                 "host integrates it; advanceTo is for co-simulation");
    requireFinite(fn, "time", t);
    const double now = m.integ->getTime();
    if (t < now - kTimeEps)
        throw EmbedError(EmbedError::InvalidArgument,
                         "advanceTo: host time " + num(t) + " s is before the leg's time " + num(now) + " s (time only advances)");
    m.mode = Impl::Mode::CoSimulation;
    double t_sync = t;
    if (m.options.leg_step > 0) t_sync = m.options.leg_step * std::floor(t / m.options.leg_step + 1e-9);
    if (!(t_sync > now + kTimeEps)) return;
    if (m.dt_out > 0) {  // a host time within round-off of an output time is that time
        const double grid = std::round(t_sync / m.dt_out) * m.dt_out;
        if (std::abs(grid - t_sync) <= kTimeEps) t_sync = grid;
    }

    if (m.dt_out > 0) {  // the recording this advance adds must fit in memory (checked before allocating)
        const double samples = double(m.next_sample) + std::floor((t_sync - now) / m.dt_out + 1e-9) + 1;
        const double bytes = samples * double(std::max<std::size_t>(1, m.channels.size())) * sizeof(double);
        if (!(bytes <= kMaxRecordingBytes))
            throw EmbedError(EmbedError::InvalidArgument,
                             "advanceTo: recording to t = " + num(t_sync) + " s at " + num(m.options.output_rate) +
                                 " Hz would hold " + num(bytes / 1e9) + " GB of channels, above the limit of " +
                                 num(kMaxRecordingBytes / 1e9) + " GB: lower the output rate (0: no recording)");
    }
    if (m.applyInputs(m.updState(), t_sync)) m.integ->reinitialize(Stage::Time, false);
    for (;;) {
        const double next_out = m.dt_out > 0 ? m.next_sample * m.dt_out : Infinity;
        if (next_out <= t_sync) {
            m.integrateTo(next_out);
            m.recordSample(m.next_sample);
            if (next_out == t_sync) break;
        } else {
            m.integrateTo(t_sync);
            break;
        }
    }
}

// ---- derivative mode ------------------------------------------------------------------

int LegInstance::getStateSize() const { return impl_->state().getNY(); }

void LegInstance::getState(double& t, double* y) const {
    const State& s = impl_->state();
    t = s.getTime();
    const Vector& Y = s.getY();
    for (int i = 0; i < Y.size(); ++i) y[i] = Y[i];
}

void LegInstance::setState(double t, const double* y) {
    Impl& m = *impl_;
    const char* fn = "setState";
    m.requireUsable(fn);
    if (m.mode == Impl::Mode::CoSimulation)
        throw EmbedError(EmbedError::WrongOrder,
                         "setState: this leg is in co-simulation mode (advanceTo was called): it integrates itself; "
                         "setState and calcStateDerivative are for derivative mode");
    requireFinite(fn, "time", t);
    State& s = m.updState();
    const int n = s.getNY();
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(y[i]))
            throw EmbedError(EmbedError::InvalidArgument, "setState: y[" + std::to_string(i) + "] is not finite (" + num(y[i]) + ")");
    m.mode = Impl::Mode::Derivative;
    s.setTime(t);
    Vector& Y = s.updY();
    for (int i = 0; i < n; ++i) Y[i] = y[i];
    m.applyInputs(s);
    m.system().prescribe(s);
    ++m.version;
}

void LegInstance::calcStateDerivative(double* ydot) {
    Impl& m = *impl_;
    m.requireUsable("calcStateDerivative");
    if (m.mode == Impl::Mode::CoSimulation)
        throw EmbedError(EmbedError::WrongOrder, "calcStateDerivative: this leg is in co-simulation mode (advanceTo was "
                                                 "called); derivatives are for derivative mode");
    m.mode = Impl::Mode::Derivative;
    State& s = m.updState();
    m.applyInputs(s);
    m.system().realize(s, Stage::Acceleration);
    const Vector& YD = s.getYDot();
    for (int i = 0; i < YD.size(); ++i)
        if (!std::isfinite(YD[i]))
            throw EmbedError(EmbedError::Solver, "calcStateDerivative: ydot[" + std::to_string(i) + "] is not finite (" +
                                                     num(YD[i]) + ") at t = " + num(s.getTime()) +
                                                     " s: the state is outside what the leg can take");
    for (int i = 0; i < YD.size(); ++i) ydot[i] = YD[i];
}

// ---- outputs --------------------------------------------------------------------------

double LegInstance::getTime() const { return impl_->state().getTime(); }
const State& LegInstance::getCurrentState() const { return impl_->state(); }

SpatialVec LegInstance::getKneeWrench() const {
    const Impl& m = *impl_;
    if (m.wrench_version != m.version) {
        m.realize(Stage::Acceleration);
        Vector_<SpatialVec> R;
        m.leg->getMatter().calcMobilizerReactionForces(m.state(), R);
        const SpatialVec& W = R[m.leg->getKneeMountBody().getMobilizedBodyIndex()];  // by the mount on the leg
        m.wrench = SpatialVec(-W[0], -W[1]);
        m.wrench_version = m.version;
    }
    return m.wrench;
}

Transform LegInstance::getLinkPose(int link) const {
    const Impl& m = *impl_;
    m.requireLink("getLinkPose", link);
    m.realize(Stage::Position);
    return m.leg->getMatter().getMobilizedBody(m.link_body[link]).getBodyTransform(m.state()) * m.X_BL[link];
}

SpatialVec LegInstance::getLinkVelocity(int link) const {
    const Impl& m = *impl_;
    m.requireLink("getLinkVelocity", link);
    m.realize(Stage::Velocity);
    return m.leg->getMatter().getMobilizedBody(m.link_body[link]).findFrameVelocityInGround(m.state(), m.X_BL[link]);
}

void LegInstance::findPointKinematics(int link, const Vec3& p_L, Vec3& p_G, Vec3& v_G) const {
    const Impl& m = *impl_;
    m.requireLink("findPointKinematics", link);
    requireFinite("findPointKinematics", "point", p_L);
    m.realize(Stage::Velocity);
    const MobilizedBody& b = m.leg->getMatter().getMobilizedBody(m.link_body[link]);
    const Vec3 p_B = m.X_BL[link] * p_L;
    p_G = b.findStationLocationInGround(m.state(), p_B);
    v_G = b.findStationVelocityInGround(m.state(), p_B);
}

Energies LegInstance::getEnergies() const {
    const Impl& m = *impl_;
    m.realize(Stage::Acceleration);
    double e[5];
    m.energy_sampler.sample(m.state(), e);
    return {e[0], e[1], e[2], e[3], e[4]};
}

const std::vector<ChannelSpec>& LegInstance::getChannels() const { return impl_->channels; }

void LegInstance::getChannelValues(double* row) const {
    const Impl& m = *impl_;
    m.realize(Stage::Acceleration);
    m.channel_sampler.sample(m.state(), row);
    // A channel behind an instrument's dynamics reads as the instrument last recorded it
    // (its filter advances only at the output samples).
    for (std::size_t k = 0; k < m.channels.size(); ++k)
        if (m.reading.filters(k) && !m.recorded.channels[k].values.empty()) row[k] = m.recorded.channels[k].values.back();
}

const ChannelSet& LegInstance::getRecordedChannels() const { return impl_->recorded; }

int LegInstance::findQuantity(const std::string& name) const {
    const auto& n = impl_->quantity_names;
    for (std::size_t i = 0; i < n.size(); ++i)
        if (n[i] == name) return int(i);
    throw EmbedError(EmbedError::NotFound, "findQuantity: this leg has no quantity '" + name +
                                               "' (Leg::getQuantityNames lists them; docs/channels.md)");
}

double LegInstance::getQuantity(int index) const {
    const Impl& m = *impl_;
    if (index < 0 || index >= int(m.quantity_names.size()))
        throw EmbedError(EmbedError::InvalidArgument, "getQuantity: quantity index " + std::to_string(index) +
                                                          " is out of range [0, " + std::to_string(m.quantity_names.size()) + ")");
    auto& smp = m.quantity_samplers[index];
    if (!smp) smp.reset(new Leg::Sampler(m.leg->makeSampler({m.quantity_names[index]})));
    m.realize(Stage::Acceleration);
    double v = 0;
    smp->sample(m.state(), &v);
    return v;
}

long LegInstance::getStepCount() const { return impl_->integ->getNumStepsTaken(); }
long LegInstance::getRealizationCount() const { return impl_->integ->getNumRealizations(); }

}  // namespace thorlx::embed
