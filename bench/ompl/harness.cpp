// bench/ompl/harness.cpp: OMPL's RRT-Connect, PRM, RRT* and BIT* on the maps bppt exports
// (`bppt experiment compare --export-cases FILE`), with the same exact collision test as
// bppt's World (closed rectangles, or rectangles within a clearance), one JSON line per run.
//
// Built and run only by scripts/bench-ompl.sh, never by the default test run.
//
//   harness CASES.txt --seed S --time SECONDS [--radius METRES] [--planners A,B,...]
//
// RRT-Connect and PRM stop at their first exact solution (as bppt's planners return their
// first answer); RRT* and BIT* are anytime planners and spend the whole time budget improving
// the path, as they are meant to be used. No path simplification is applied to them, except
// in "RRTConnect+simplify": RRT-Connect's first solution then SimpleSetup::simplifySolution(),
// the configuration OMPL's tutorials use and the one issue #9 measured, timed together.
// "DubinsRRTConnect+simplify" solves bppt's own problem, a curve the vehicle can turn: OMPL's
// Dubins state space (turning radius --radius, 5 m for bppt's default 5 m/s at 1 rad/s), eight
// start and eight goal headings (bppt leaves both free), OMPL's Dubins motion validator
// checking states every 0.5 m, then simplifySolution(); its path is then checked every 5 cm
// with the exact point test, untimed, and counts as found only if clear.
// "RRTConnect+simplify@0.5m" is RRT-Connect + simplify in the plane as OMPL is usually set up,
// with a state validity checker only: OMPL's DiscreteMotionValidator then checks each motion at
// states every 0.5 m (the Dubins run's resolution; OMPL's default, 1 % of the area's extent, is
// 5 m on a 512 m city and steps over its 2 m walls); its polyline is then checked exactly,
// untimed, and counts as found only if clear.

#include <ompl/base/MotionValidator.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Rect {
    double x0, y0, x1, y1;
};

// Buckets of the obstacle grid along each side.
constexpr int GRID = 64;

// The obstacles of one map and the exact point and segment tests of bppt's World.
class World {
public:
    double ax0 = 0, ay0 = 0, ax1 = 0, ay1 = 0, clearance = 0;
    std::vector<Rect> rects;

    void index() {
        cw_ = (ax1 - ax0) / GRID;
        ch_ = (ay1 - ay0) / GRID;
        cells_.assign(GRID * GRID, {});
        for (size_t i = 0; i < rects.size(); ++i) {
            const Rect &r = rects[i];
            int cx0, cy0, cx1, cy1;
            cell_range(r.x0 - clearance, r.y0 - clearance, r.x1 + clearance, r.y1 + clearance, cx0, cy0, cx1, cy1);
            for (int cy = cy0; cy <= cy1; ++cy)
                for (int cx = cx0; cx <= cx1; ++cx) cells_[cy * GRID + cx].push_back(i);
        }
        stamp_.assign(rects.size(), 0);
    }

    bool point_free(double x, double y) const {
        if (x < ax0 || x > ax1 || y < ay0 || y > ay1) return false;
        int cx0, cy0, cx1, cy1;
        cell_range(x, y, x, y, cx0, cy0, cx1, cy1);
        for (size_t i : cells_[cy0 * GRID + cx0])
            if (point_hits(rects[i], x, y)) return false;
        return true;
    }

    bool segment_free(double x0, double y0, double x1, double y1) const {
        if (!point_free(x0, y0) || !point_free(x1, y1)) return false;
        int cx0, cy0, cx1, cy1;
        cell_range(std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1), cx0, cy0, cx1, cy1);
        ++tick_;
        for (int cy = cy0; cy <= cy1; ++cy)
            for (int cx = cx0; cx <= cx1; ++cx)
                for (size_t i : cells_[cy * GRID + cx]) {
                    if (stamp_[i] == tick_) continue;
                    stamp_[i] = tick_;
                    if (segment_hits(rects[i], x0, y0, x1, y1)) return false;
                }
        return true;
    }

private:
    double cw_ = 1, ch_ = 1;
    std::vector<std::vector<size_t>> cells_;
    mutable std::vector<unsigned> stamp_;
    mutable unsigned tick_ = 0;

    void cell_range(double x0, double y0, double x1, double y1, int &cx0, int &cy0, int &cx1, int &cy1) const {
        auto cx = [&](double x) { return std::clamp(int(std::floor((x - ax0) / cw_)), 0, GRID - 1); };
        auto cy = [&](double y) { return std::clamp(int(std::floor((y - ay0) / ch_)), 0, GRID - 1); };
        cx0 = cx(x0); cy0 = cy(y0); cx1 = cx(x1); cy1 = cy(y1);
    }

    static double point_rect(const Rect &r, double x, double y) {
        double dx = std::max({r.x0 - x, 0.0, x - r.x1});
        double dy = std::max({r.y0 - y, 0.0, y - r.y1});
        return std::hypot(dx, dy);
    }

    bool point_hits(const Rect &r, double x, double y) const {
        if (clearance == 0) return x >= r.x0 && x <= r.x1 && y >= r.y0 && y <= r.y1;
        return point_rect(r, x, y) <= clearance;
    }

    // Liang-Barsky: the closed segment meets the closed rectangle.
    static bool segment_meets(const Rect &r, double x0, double y0, double x1, double y1) {
        double t0 = 0, t1 = 1, dx = x1 - x0, dy = y1 - y0;
        const double p[4] = {-dx, dx, -dy, dy};
        const double q[4] = {x0 - r.x0, r.x1 - x0, y0 - r.y0, r.y1 - y0};
        for (int i = 0; i < 4; ++i) {
            if (p[i] == 0) {
                if (q[i] < 0) return false;
            } else {
                double t = q[i] / p[i];
                if (p[i] < 0) t0 = std::max(t0, t); else t1 = std::min(t1, t);
                if (t0 > t1) return false;
            }
        }
        return true;
    }

    static double point_segment(double px, double py, double x0, double y0, double x1, double y1) {
        double dx = x1 - x0, dy = y1 - y0, l2 = dx * dx + dy * dy;
        double t = l2 > 0 ? std::clamp(((px - x0) * dx + (py - y0) * dy) / l2, 0.0, 1.0) : 0.0;
        return std::hypot(px - (x0 + t * dx), py - (y0 + t * dy));
    }

    bool segment_hits(const Rect &r, double x0, double y0, double x1, double y1) const {
        if (segment_meets(r, x0, y0, x1, y1)) return true;
        if (clearance == 0) return false;
        // Apart: the nearest points are a segment end and the rectangle, or a corner and the segment.
        double d = std::min(point_rect(r, x0, y0), point_rect(r, x1, y1));
        const double cx[4] = {r.x0, r.x1, r.x1, r.x0}, cy[4] = {r.y0, r.y0, r.y1, r.y1};
        for (int i = 0; i < 4; ++i) d = std::min(d, point_segment(cx[i], cy[i], x0, y0, x1, y1));
        return d <= clearance;
    }
};

struct Case {
    std::string id;
    World world;
    double sx = 0, sy = 0, gx = 0, gy = 0;
};

static std::vector<Case> read_cases(const std::string &path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    std::string word;
    size_t n = 0;
    in >> word >> n;
    if (word != "cases") throw std::runtime_error(path + ": does not start with 'cases N'");
    std::vector<Case> cases(n);
    for (Case &c : cases) {
        size_t k = 0;
        in >> word >> c.id >> word >> c.world.ax0 >> c.world.ay0 >> c.world.ax1 >> c.world.ay1 >> word >> c.sx >> c.sy
           >> word >> c.gx >> c.gy >> word >> c.world.clearance >> word >> k;
        if (!in) throw std::runtime_error(path + ": bad case " + c.id);
        c.world.rects.resize(k);
        for (Rect &r : c.world.rects) in >> r.x0 >> r.y0 >> r.x1 >> r.y1;
        c.world.index();
    }
    return cases;
}

static double sx_(const ob::State *s) { return s->as<ob::RealVectorStateSpace::StateType>()->values[0]; }
static double sy_(const ob::State *s) { return s->as<ob::RealVectorStateSpace::StateType>()->values[1]; }

// Solves under `budget` seconds, then simplifies a found path when `simplify`, timed together;
// returns whether an exact path was found and the milliseconds spent.
static std::pair<bool, double> solve_timed(og::SimpleSetup &ss, double budget, bool simplify) {
    auto t0 = std::chrono::steady_clock::now();
    // The budget as a condition the planner polls each iteration: solve(seconds) would start a
    // timer thread, whose start and join add about a millisecond to a plan that takes a tenth
    // of one (half the RRT-Connect runs measured 1.3 ms that way).
    auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(budget));
    ob::PlannerTerminationCondition ptc([deadline] { return std::chrono::steady_clock::now() >= deadline; });
    ob::PlannerStatus status = ss.solve(ptc);
    // OMPL's usual finish: shortcut, reduce vertices and smooth until nothing improves
    // (PathSimplifier::simplifyMax), timed with the plan.
    if (simplify && status == ob::PlannerStatus::EXACT_SOLUTION) ss.simplifySolution();
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return {status == ob::PlannerStatus::EXACT_SOLUTION && ss.haveExactSolutionPath(), ms};
}

// One run's JSON line; `max_curvature` only for planners whose curves have a bound (< 0: none).
static std::string run_line(const Case &c, const std::string &name, unsigned long seed, bool found, double length,
                            double ms, size_t vertices, double budget, double max_curvature = -1) {
    std::ostringstream line;
    line.precision(10);
    line << "{\"case\":\"" << c.id << "\",\"planner\":\"" << name << "\",\"seed\":" << seed
         << ",\"found\":" << (found ? "true" : "false") << ",\"length\":" << length << ",\"ms\":" << ms
         << ",\"vertices\":" << vertices;
    if (max_curvature >= 0) line << ",\"max_curvature\":" << max_curvature;
    line << ",\"budget_s\":" << budget << "}";
    return line.str();
}

static void print_run(const Case &c, const std::string &name, unsigned long seed, bool found, double length,
                      double ms, size_t vertices, double budget) {
    std::cout << run_line(c, name, seed, found, length, ms, vertices, budget) << std::endl;
}

// The map's area as the bounds of a state space's x and y.
static ob::RealVectorBounds area_bounds(const World &w) {
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, w.ax0); bounds.setHigh(0, w.ax1);
    bounds.setLow(1, w.ay0); bounds.setHigh(1, w.ay1);
    return bounds;
}

// OMPL's Dubins RRT-Connect with simplification (see the top of the file); the run's JSON line.
static std::string dubins_run(const Case &c, double radius, unsigned long seed, double budget) {
    const std::string name = "DubinsRRTConnect+simplify";
    auto space = std::make_shared<ob::DubinsStateSpace>(radius);
    space->setBounds(area_bounds(c.world));
    og::SimpleSetup ss(space);
    const World *w = &c.world;
    auto xy = [](const ob::State *s) {
        auto *se2 = s->as<ob::SE2StateSpace::StateType>();
        return std::make_pair(se2->getX(), se2->getY());
    };
    ss.setStateValidityChecker([w, xy](const ob::State *s) {
        auto [x, y] = xy(s);
        return w->point_free(x, y);
    });
    auto si = ss.getSpaceInformation();
    si->setMotionValidator(std::make_shared<ob::DubinsMotionValidator>(si));
    si->setStateValidityCheckingResolution(0.5 / space->getMaximumExtent());
    constexpr int HEADINGS = 8;
    auto goals = std::make_shared<ob::GoalStates>(si);
    for (int k = 0; k < HEADINGS; ++k) {
        ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
        double psi = 2.0 * M_PI * k / HEADINGS;
        start->setXY(c.sx, c.sy); start->setYaw(psi);
        goal->setXY(c.gx, c.gy); goal->setYaw(psi);
        ss.addStartState(start);
        goals->addState(goal);
    }
    ss.setGoal(goals);
    ss.setPlanner(std::make_shared<og::RRTConnect>(si));
    auto [found, ms] = solve_timed(ss, budget, true);
    double length = 0;
    size_t vertices = 0;
    if (found) {
        og::PathGeometric &p = ss.getSolutionPath();
        vertices = p.getStateCount();
        length = p.length();
        // Our own dense check of the curve (every 5 cm), untimed: a curve through a wall is
        // not found.
        og::PathGeometric dense(p);
        dense.interpolate(std::max<size_t>(2, size_t(std::ceil(length / 0.05)) + 1));
        for (size_t i = 0; found && i < dense.getStateCount(); ++i) {
            auto [x, y] = xy(dense.getState(i));
            found = w->point_free(x, y);
        }
    }
    return run_line(c, name, seed, found, length, ms, vertices, budget, 1.0 / radius);
}

// Motions checked exactly, as bppt's World::segment_free does (not by sampling at a resolution).
class ExactMotion : public ob::MotionValidator {
public:
    ExactMotion(const ob::SpaceInformationPtr &si, const World *w) : ob::MotionValidator(si), w_(w) {}

    bool checkMotion(const ob::State *a, const ob::State *b) const override {
        bool ok = w_->segment_free(sx_(a), sy_(a), sx_(b), sy_(b));
        if (ok) ++valid_; else ++invalid_;
        return ok;
    }

    bool checkMotion(const ob::State *a, const ob::State *b, std::pair<ob::State *, double> &last) const override {
        if (checkMotion(a, b)) return true;
        // The last valid fraction, by bisection on the exact test.
        double lo = 0, hi = 1;
        for (int i = 0; i < 30; ++i) {
            double mid = 0.5 * (lo + hi);
            double x = sx_(a) + mid * (sx_(b) - sx_(a)), y = sy_(a) + mid * (sy_(b) - sy_(a));
            if (w_->segment_free(sx_(a), sy_(a), x, y)) lo = mid; else hi = mid;
        }
        if (last.first) si_->getStateSpace()->interpolate(a, b, lo, last.first);
        last.second = lo;
        return false;
    }

private:
    const World *w_;
};

static ob::PlannerPtr make_planner(const std::string &name, const ob::SpaceInformationPtr &si) {
    if (name == "RRTConnect" || name.rfind("RRTConnect+simplify", 0) == 0) return std::make_shared<og::RRTConnect>(si);
    if (name == "PRM") return std::make_shared<og::PRM>(si);
    if (name == "RRTstar") return std::make_shared<og::RRTstar>(si);
    return std::make_shared<og::BITstar>(si);
}

int main(int argc, char **argv) {
    if (argc < 2) {
        std::cerr << "usage: harness CASES.txt [--seed S] [--time SECONDS] [--radius METRES] [--planners A,B]\n";
        return 2;
    }
    unsigned long seed = 1;
    double budget = 1.0;
    double radius = 5.0;
    std::string only;  // comma-separated planner names; empty: all of them
    for (int i = 2; i + 1 < argc; i += 2) {
        std::string a = argv[i];
        if (a == "--seed") seed = std::stoul(argv[i + 1]);
        else if (a == "--time") budget = std::stod(argv[i + 1]);
        else if (a == "--radius") radius = std::stod(argv[i + 1]);
        else if (a == "--planners") only = "," + std::string(argv[i + 1]) + ",";
        else {
            std::cerr << "harness: unknown option '" << a << "'\n";
            return 2;
        }
    }
    auto wanted = [&only](const std::string &name) {
        return only.empty() || only.find("," + name + ",") != std::string::npos;
    };
    const std::vector<std::string> planners = {"RRTConnect", "RRTConnect+simplify", "RRTConnect+simplify@0.5m", "PRM", "RRTstar", "BITstar"};
    for (size_t from = 1; from < only.size();) {
        size_t to = only.find(',', from);
        std::string name = only.substr(from, to - from);
        if (!name.empty() && name != "DubinsRRTConnect+simplify" &&
            std::find(planners.begin(), planners.end(), name) == planners.end()) {
            std::cerr << "harness: unknown planner '" << name << "'\n";
            return 2;
        }
        from = to + 1;
    }
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);  // before any planner draws (one process per seed)
    std::vector<Case> cases;
    try {
        cases = read_cases(argv[1]);
    } catch (const std::exception &e) {
        std::cerr << "harness: " << e.what() << "\n";
        return 2;
    }
    for (const Case &c : cases) {
        if (wanted("DubinsRRTConnect+simplify")) {
            // OMPL 1.5.2's Dubins space can fail one of its own assertions (`dubinsLSL`'s
            // `fabs(p * sin(alpha + t) + ca - cb) < 2 * DUBINS_EPS`) on some draws and abort: the
            // run goes in a child process, and a run that dies is reported as crashed, not found,
            // without a time.
            // The line is printed once the run and its check are over (an abort on the way prints
            // nothing), and a child that hangs is stopped well past the budget. (The child's
            // first writes to pages it shares with the parent fault them in, inside its timed
            // solve: a small cost on OMPL's side.)
            std::cout.flush();
            pid_t child = fork();
            if (child == 0) {
                alarm(static_cast<unsigned>(std::ceil(budget)) + 30);
                std::string line = dubins_run(c, radius, seed, budget);
                std::cout << line << std::endl;
                _exit(0);
            }
            int status = 0;
            if (child < 0 || waitpid(child, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
                std::cout << "{\"case\":\"" << c.id << "\",\"planner\":\"DubinsRRTConnect+simplify\",\"seed\":" << seed
                          << ",\"found\":false,\"length\":0,\"ms\":null,\"vertices\":0,\"crashed\":true,\"budget_s\":"
                          << budget << "}" << std::endl;
            }
        }
        for (const std::string &name : planners) {
            if (!wanted(name)) continue;
            auto space = std::make_shared<ob::RealVectorStateSpace>(2);
            space->setBounds(area_bounds(c.world));
            og::SimpleSetup ss(space);
            const World *w = &c.world;
            ss.setStateValidityChecker([w](const ob::State *s) { return w->point_free(sx_(s), sy_(s)); });
            auto si = ss.getSpaceInformation();
            bool discrete = name == "RRTConnect+simplify@0.5m";
            if (discrete) si->setStateValidityCheckingResolution(0.5 / space->getMaximumExtent());
            else si->setMotionValidator(std::make_shared<ExactMotion>(si, w));
            ob::ScopedState<> start(space), goal(space);
            start[0] = c.sx; start[1] = c.sy; goal[0] = c.gx; goal[1] = c.gy;
            ss.setStartAndGoalStates(start, goal);
            auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
            bool simplify = name == "RRTConnect+simplify" || discrete;
            bool first = name == "RRTConnect" || simplify || name == "PRM";
            objective->setCostThreshold(first ? ob::Cost(std::numeric_limits<double>::infinity()) : ob::Cost(0.0));
            ss.setOptimizationObjective(objective);
            ss.setPlanner(make_planner(name, si));
            auto [found, ms] = solve_timed(ss, budget, simplify);
            double length = 0;
            size_t vertices = 0;
            if (found) {
                og::PathGeometric &p = ss.getSolutionPath();
                vertices = p.getStateCount();
                for (size_t i = 0; i + 1 < vertices; ++i) {
                    const ob::State *a = p.getState(i), *b = p.getState(i + 1);
                    // Our own exact check of the returned path: a path through a wall is not found.
                    found = found && w->segment_free(sx_(a), sy_(a), sx_(b), sy_(b));
                    length += std::hypot(sx_(b) - sx_(a), sy_(b) - sy_(a));
                }
            }
            print_run(c, name, seed, found, length, ms, vertices, budget);
        }
    }
    return 0;
}
