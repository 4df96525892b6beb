// fmu_reference: the run the FMU test compares against, done directly through
// thorlx::embed::LegInstance (no FMU code): the same inputs at the same communication
// points, coupled as docs/embedding.md says the FMU couples them (the knee target at
// the step's end is the input position moved on at the input velocity; the foot load
// held over the step), and the FMU's default options.
//
//   fmu_reference MODEL.urdf CHANNELS.csv INPUTS.csv OUT.csv [GRAVITY_Z]
//
// INPUTS.csv: a header "time,knee.x,...,foot_load.Fz" and one row per communication
// point. OUT.csv: time and the outputs listed below, one row per communication point.
// Prints the leg's mass (kg) on stdout.

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "thorlx/channel_table.h"
#include "thorlx/embed/leg_instance.h"
#include "thorlx/model_description.h"

namespace {

const char* const kInputs[] = {"knee.x",  "knee.y",  "knee.z",  "knee.vx",     "knee.vy",
                               "knee.vz", "foot_load.Fx", "foot_load.Fy", "foot_load.Fz"};

}  // namespace

int main(int argc, char** argv) {
    if (argc != 5 && argc != 6) {
        std::cerr << "usage: fmu_reference MODEL.urdf CHANNELS.csv INPUTS.csv OUT.csv [GRAVITY_Z]\n";
        return 2;
    }
    try {
        // The inputs table.
        std::ifstream in(argv[3]);
        std::string line;
        if (!std::getline(in, line)) throw std::runtime_error(std::string("empty inputs file ") + argv[3]);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::vector<std::string> header;
        {
            std::stringstream hs(line);
            for (std::string f; std::getline(hs, f, ',');) header.push_back(f);
        }
        std::map<std::string, int> col;
        for (std::size_t c = 0; c < header.size(); ++c) col[header[c]] = int(c);
        if (!col.count("time")) throw std::runtime_error("the inputs have no 'time' column");
        std::vector<std::vector<double>> rows;
        while (std::getline(in, line)) {
            if (!line.empty() && line.back() == '\r') line.pop_back();
            std::vector<double> r;
            std::stringstream ls(line);
            for (std::string f; std::getline(ls, f, ',');) r.push_back(std::stod(f));
            if (r.size() != header.size()) throw std::runtime_error("a row of the inputs has the wrong length");
            rows.push_back(r);
        }
        for (const auto& c : col)
            if (c.first != "time" && std::find(std::begin(kInputs), std::end(kInputs), c.first) == std::end(kInputs))
                throw std::runtime_error("the inputs have an unknown column '" + c.first + "'");
        auto value = [&](std::size_t i, const char* name) { return col.count(name) ? rows[i][col[name]] : 0.0; };

        // The leg, as the FMU builds it with its default parameters.
        thorlx::LegConfiguration config;
        config.host_knee_mount = true;
        if (argc == 6) config.gravity = SimTK::Vec3(0, 0, std::stod(argv[5]));
        thorlx::embed::LegInstance::Options options;
        options.solver.integrator = "rk3";
        options.solver.accuracy = 1e-5;
        options.solver.fixed_step = 1e-5;
        options.leg_step = 0;
        options.output_rate = 0;
        thorlx::embed::LegInstance leg(thorlx::readModelFile(argv[1]), config, thorlx::readChannelTable(argv[2]),
                                       options);
        SimTK::Vec3 ball;
        const int foot = leg.findSite("ball_of_foot", ball);
        const std::vector<std::string> quantities = {"lower_load_cell.Fz", "lower_load_cell.Fx", "upper_load_cell.Fz",
                                                     "achilles_cable.tension", "ankle_dorsi.angle"};
        std::vector<int> q;
        for (const auto& name : quantities) q.push_back(leg.findQuantity(name));

        std::ofstream out(argv[4]);
        out.precision(17);
        out << "time";
        for (const auto& name : quantities) out << "," << name;
        out << ",knee_wrench.Fx,knee_wrench.Fz,knee_wrench.My,foot_load_point.z\n";
        const double t0 = rows.at(0)[col["time"]];
        auto write = [&](double t) {
            out << t;
            for (int k : q) out << "," << leg.getQuantity(k);
            const SimTK::SpatialVec w = leg.getKneeWrench();
            SimTK::Vec3 p, v;
            leg.findPointKinematics(foot, ball, p, v);
            out << "," << w[1][0] << "," << w[1][2] << "," << w[0][1] << "," << p[2] << "\n";
        };
        auto apply = [&](std::size_t i, double t_end, double h) {
            SimTK::Vec3 p, v, f;
            for (int k = 0; k < 3; ++k) {
                p[k] = value(i, kInputs[k]);
                v[k] = value(i, kInputs[3 + k]);
                f[k] = value(i, kInputs[6 + k]);
            }
            leg.setKneeTarget(t_end, SimTK::Transform(SimTK::Rotation(), p + v * h), SimTK::Vec3(0), v);
            leg.setLinkLoad(foot, ball, f);
        };
        apply(0, 0, 0);
        write(t0);
        for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
            const double tc = rows[i][col["time"]], h = rows[i + 1][col["time"]] - tc;
            apply(i, tc + h - t0, h);
            leg.advanceTo(tc + h - t0);
            write(tc + h);
        }
        std::cout << leg.getLeg().calcLegMass() << "\n";
    } catch (const std::exception& e) {
        std::cerr << "fmu_reference: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
