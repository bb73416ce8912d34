#include "experiments/planner_bench/ompl_laplace_planner.hpp"

#include <ompl/base/Planner.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

namespace tagalong {

namespace ob = ompl::base;

namespace {

class LaplaceOmplPlanner : public ob::Planner {
 public:
  LaplaceOmplPlanner(const ob::SpaceInformationPtr& si, OccupancyGrid grid, planning::PlanningOptions opts)
      : ob::Planner(si, "laplace"), grid_(std::move(grid)), opts_(opts) {
    specs_.approximateSolutions = false;
    specs_.optimizingPaths = false;
    specs_.multithreaded = false;
  }

  ob::PlannerStatus solve(const ob::PlannerTerminationCondition&) override {
    checkValidity();
    const ob::State* st = pis_.nextStart();
    if (!st) return ob::PlannerStatus::INVALID_START;
    const auto* goal = dynamic_cast<const ob::GoalState*>(pdef_->getGoal().get());
    if (!goal) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    const auto* s = st->as<ob::RealVectorStateSpace::StateType>();
    const auto* g = goal->getState()->as<ob::RealVectorStateSpace::StateType>();
    // The potential depends on the goal only; it is solved again per solve()
    // so that a benchmark's time includes it.
    planner_ = std::make_unique<planning::LaplacePlanner>(grid_, opts_);
    const planning::PlanResult r = planner_->plan({s->values[0], s->values[1]}, {g->values[0], g->values[1]});
    last_path_ = r.path_m;
    switch (r.status) {
      case planning::PlanStatus::Ok: break;
      case planning::PlanStatus::StartInvalid: return ob::PlannerStatus::INVALID_START;
      case planning::PlanStatus::GoalInvalid: return ob::PlannerStatus::INVALID_GOAL;
      default: return ob::PlannerStatus::ABORT;  // no path, or a stalled descent
    }
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
    ob::State* tmp = si_->allocState();
    for (const auto& p : r.path_m) {
      auto* v = tmp->as<ob::RealVectorStateSpace::StateType>();
      v->values[0] = p.x();
      v->values[1] = p.y();
      path->append(tmp);
    }
    si_->freeState(tmp);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }

  void clear() override {
    ob::Planner::clear();
    planner_.reset();
    last_path_.clear();
  }

  planning::LaplacePlanner* last(std::vector<Eigen::Vector2d>* path) {
    if (path) *path = last_path_;
    return planner_.get();
  }

 private:
  OccupancyGrid grid_;
  planning::PlanningOptions opts_;
  std::unique_ptr<planning::LaplacePlanner> planner_;
  std::vector<Eigen::Vector2d> last_path_;
};

}  // namespace

std::shared_ptr<ob::Planner> make_ompl_laplace_planner(const ob::SpaceInformationPtr& si, const OccupancyGrid& grid,
                                                       const planning::PlanningOptions& opts) {
  return std::make_shared<LaplaceOmplPlanner>(si, grid, opts);
}

planning::LaplacePlanner* ompl_laplace_last(ob::Planner& p, std::vector<Eigen::Vector2d>* path_m) {
  auto* l = dynamic_cast<LaplaceOmplPlanner*>(&p);
  return l ? l->last(path_m) : nullptr;
}

}  // namespace tagalong
