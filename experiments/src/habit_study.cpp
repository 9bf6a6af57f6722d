#include "seekd/experiments/habit_study.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <optional>
#include <random>

#include "seekd/experiments/box_plot.hpp"
#include "seekd/experiments/format.hpp"
#include "seekd/experiments/home_generator.hpp"
#include "seekd/maps/costmap.hpp"
#include "seekd/maps/viewpoints.hpp"
#include "seekd/planner/expected_time.hpp"
#include "seekd/planner/path_oracle.hpp"
#include "seekd/planner/strategy.hpp"

namespace seekd::experiments {
namespace {

constexpr double kDay = 86400;
constexpr int kPasses = 5;  // a search gives up after sweeping the home this many times

// A home as the study plans it: every reachable location, and per target P(at location) from
// the annotated categories (instance indices).
struct StudyHome {
  planner::TimeInstance instance;
  std::vector<std::vector<double>> annotated;  // per target
};

std::optional<StudyHome> Prepare(const GeneratedHome& home, const HabitStudyOptions& options,
                                 std::uint64_t seed) {
  const maps::Costmap costmap(home.grid);
  const auto start_cell = costmap.CellAt(home.start.head<2>());
  const auto component = costmap.Components()[costmap.Index(*start_cell)];
  std::mt19937_64 rng(seed);
  std::vector<planner::ExpectedTimeInput> inputs;
  for (const auto& l : home.locations) {
    planner::ExpectedTimeInput in;
    in.id = in.name = l.name;
    in.target_probabilities = {1.0};  // every location is planned
    in.viewpoints = maps::GenerateViewpoints(l.polygon, costmap, component, {}, rng);
    in.search_s = planner::EstimateSearchSeconds(planner::Strategy::kStepByStep, {}, l.polygon,
                                                 options.speed_mps);
    inputs.push_back(std::move(in));
  }
  planner::PathOracle oracle(costmap);
  auto built = planner::BuildTimeInstance(inputs, home.start.head<2>(), options.speed_mps, oracle);
  const int n = static_cast<int>(built.planned.size());
  if (n < 3 || n > options.max_locations) return std::nullopt;
  StudyHome out{built.instance, {}};
  const planner::ProbabilityTable table;
  for (const auto& target : home.targets) {
    std::vector<PriorCategory> column;
    for (const auto& l : home.locations) column.push_back(l.priors.at(target));
    const auto p = planner::LocationProbabilities(column, table);
    std::vector<double> planned;
    for (std::size_t k : built.planned) planned.push_back(p[k]);
    out.annotated.push_back(std::move(planned));
  }
  return out;
}

// Two or three favourite places (the first, half the time, one the annotation calls most
// likely) among those not annotated impossible; `new_place` spread over the others.
std::vector<double> MakeHabit(const std::vector<double>& annotated, double new_place,
                              std::mt19937_64& rng) {
  std::vector<std::size_t> allowed, top;
  const double best = *std::max_element(annotated.begin(), annotated.end());
  for (std::size_t i = 0; i < annotated.size(); ++i) {
    if (annotated[i] <= 0) continue;
    allowed.push_back(i);
    if (annotated[i] >= best * 0.999) top.push_back(i);
  }
  std::shuffle(allowed.begin(), allowed.end(), rng);
  if (std::bernoulli_distribution(0.5)(rng)) {
    const std::size_t first =
        top[std::uniform_int_distribution<std::size_t>(0, top.size() - 1)(rng)];
    std::iter_swap(allowed.begin(), std::find(allowed.begin(), allowed.end(), first));
  }
  const std::size_t favourites = std::min<std::size_t>(allowed.size(), 2 + rng() % 2);
  const std::vector<double> shares =
      favourites == 3 ? std::vector<double>{0.6, 0.3, 0.1} : std::vector<double>{0.7, 0.3};
  std::vector<double> habit(annotated.size(), 0.0);
  const std::size_t others = allowed.size() - favourites;
  const double spread = others > 0 ? new_place : 0;
  for (std::size_t k = 0; k < favourites; ++k) habit[allowed[k]] = (1 - spread) * shares[k];
  for (std::size_t k = favourites; k < allowed.size(); ++k) habit[allowed[k]] = spread / others;
  if (favourites < shares.size()) {  // a single place allowed
    habit.assign(annotated.size(), 0.0);
    habit[allowed[0]] = 1;
  }
  return habit;
}

// The expected-time order under `p`; locations it leaves out (P = 0) follow, nearest first.
std::vector<std::size_t> Order(const planner::TimeInstance& base, const std::vector<double>& p) {
  planner::TimeInstance instance = base;
  instance.probability = p;
  auto exact = planner::ExactExpectedTimeOrder(instance, 16);
  std::vector<std::size_t> order = exact.ok() ? exact->order : std::vector<std::size_t>{};
  std::vector<bool> in(p.size(), false);
  for (std::size_t i : order) in[i] = true;
  std::size_t from = order.empty() ? 0 : order.back() + 1;
  for (std::size_t added = order.size(); added < p.size(); ++added) {
    std::size_t next = p.size();
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (!in[j] && (next == p.size() || base.travel(from, j + 1) < base.travel(from, next + 1)))
        next = j;
    }
    in[next] = true;
    order.push_back(next);
    from = next + 1;
  }
  return order;
}

struct Walked {
  double seconds = 0;
  planner::SearchEvidence evidence;
};

// The robot sweeps `order` from the dock until the object (at `truth`) is seen: the k-th look at
// the right place sees it when rolls[k] < detection.
Walked Walk(const planner::TimeInstance& instance, const std::vector<std::size_t>& order,
            std::size_t truth, const std::vector<double>& rolls, double detection) {
  Walked w;
  std::size_t from = 0, looks = 0;
  for (int pass = 0; pass < kPasses; ++pass) {
    for (std::size_t i : order) {
      w.seconds += instance.travel(from, i + 1) + instance.search_s[i];
      from = i + 1;
      if (i == truth && rolls[looks++ % rolls.size()] < detection) {
        w.evidence.found_at = truth;
        return w;
      }
      w.evidence.searched.push_back(i);
    }
  }
  return w;
}

// One object followed through its searches: each method's time to find per search.
void Follow(const StudyHome& home, std::size_t target, const HabitStudyOptions& options,
            std::mt19937_64& rng, HabitStudy& study) {
  const std::vector<double>& annotated = home.annotated[target];
  std::vector<double> habit = MakeHabit(annotated, options.new_place, rng);
  const std::vector<std::size_t> annotated_order = Order(home.instance, annotated);
  std::vector<std::size_t> oracle_order = Order(home.instance, habit);
  std::vector<planner::SearchEvidence> past;
  std::optional<std::size_t> last_seen;
  std::array<std::vector<double>, kMethods> seconds;
  for (int s = 1; s <= options.searches; ++s) {
    if (s == options.change_at) {
      habit = MakeHabit(annotated, options.new_place, rng);
      oracle_order = Order(home.instance, habit);
    }
    const double now = s * kDay;
    std::discrete_distribution<std::size_t> where(habit.begin(), habit.end());
    const std::size_t truth = where(rng);
    std::vector<double> rolls(kPasses);
    for (double& r : rolls) r = std::uniform_real_distribution<double>(0, 1)(rng);
    const auto learned =
        planner::Learn(annotated, past, options.detector, options.learning, now).probabilities;
    std::vector<std::size_t> last_first = annotated_order;
    if (last_seen) {
      last_first.erase(std::find(last_first.begin(), last_first.end(), *last_seen));
      last_first.insert(last_first.begin(), *last_seen);
    }
    const double d = options.detector.detection;
    seconds[kAnnotated].push_back(Walk(home.instance, annotated_order, truth, rolls, d).seconds);
    Walked with_learning = Walk(home.instance, Order(home.instance, learned), truth, rolls, d);
    seconds[kLearned].push_back(with_learning.seconds);
    seconds[kLastSeenFirst].push_back(Walk(home.instance, last_first, truth, rolls, d).seconds);
    seconds[kOracle].push_back(Walk(home.instance, oracle_order, truth, rolls, d).seconds);
    with_learning.evidence.time_s = now;
    if (with_learning.evidence.found_at) last_seen = truth;
    past.push_back(std::move(with_learning.evidence));
  }
  for (int m = 0; m < kMethods; ++m) study.seconds[m].push_back(std::move(seconds[m]));
  ++study.objects;
}

}  // namespace

const char* HabitMethodName(int method) {
  switch (method) {
    case kAnnotated:
      return "annotated";
    case kLearned:
      return "learned";
    case kLastSeenFirst:
      return "last seen first";
    case kOracle:
      return "oracle";
    default:
      return "?";
  }
}

std::vector<double> HabitStudy::Mean(int method) const {
  std::vector<double> mean;
  const auto& per_object = seconds[method];
  if (per_object.empty()) return mean;
  mean.assign(per_object[0].size(), 0.0);
  for (const auto& s : per_object) {
    for (std::size_t i = 0; i < mean.size(); ++i) mean[i] += s[i] / per_object.size();
  }
  return mean;
}

Result<HabitStudy> RunHabitStudy(const HabitStudyOptions& options) {
  if (options.homes < 1 || options.searches < 2)
    return Status::InvalidArgument("need at least 1 home and 2 searches");
  if (options.change_at < 0 || options.change_at > options.searches)
    return Status::InvalidArgument("change_at must be 0 (never) or a search's number");
  if (!(options.new_place >= 0 && options.new_place < 1))
    return Status::InvalidArgument("new_place must lie in [0, 1)");
  SEEKD_RETURN_IF_ERROR(options.learning.Validate());
  SEEKD_RETURN_IF_ERROR(options.detector.Validate());
  HabitStudy study;
  for (std::uint64_t k = 0; study.homes < options.homes; ++k) {
    if (k > static_cast<std::uint64_t>(options.homes) * 50)
      return Status::Internal("could not generate enough homes in the location range");
    HomeOptions ho;
    ho.seed = options.seed * 1000003 + k;
    ho.rooms_x = 2 + static_cast<int>(k % 2);
    char name[32];
    std::snprintf(name, sizeof name, "habits-%04d", static_cast<int>(k));
    SEEKD_ASSIGN_OR_RETURN(auto generated, GenerateHome(ho, name));
    auto home = Prepare(generated, options, ho.seed);
    if (!home) {
      ++study.skipped_homes;
      continue;
    }
    std::mt19937_64 rng(ho.seed ^ 0x9e3779b97f4a7c15ULL);
    for (std::size_t t = 0; t < home->annotated.size(); ++t) Follow(*home, t, options, rng, study);
    ++study.homes;
  }
  return study;
}

std::string HabitStudyCsv(const HabitStudy& study) {
  std::string out = "object,search,method,seconds\n";
  for (int m = 0; m < kMethods; ++m) {
    for (std::size_t o = 0; o < study.seconds[m].size(); ++o) {
      const auto& s = study.seconds[m][o];
      for (std::size_t i = 0; i < s.size(); ++i) {
        out += std::to_string(o) + "," + std::to_string(i + 1) + "," + HabitMethodName(m) + "," +
               Fixed(s[i], 2) + "\n";
      }
    }
  }
  return out;
}

namespace {

// The mean of searches `from`..`to` (1-based, inclusive) of a per-search series.
double Window(const std::vector<double>& v, int from, int to) {
  double sum = 0;
  int n = 0;
  for (int i = std::max(1, from); i <= std::min<int>(to, static_cast<int>(v.size())); ++i, ++n) {
    sum += v[i - 1];
  }
  return n > 0 ? sum / n : 0;
}

// Five searches a window from `first` to `last`; a short rest joins the window before it.
void AddWindows(int first, int last, std::vector<std::pair<int, int>>& out) {
  const std::size_t begin = out.size();
  for (int a = first; a <= last; a += 5) out.emplace_back(a, std::min(last, a + 4));
  if (out.size() - begin >= 2 && out.back().second - out.back().first < 2) {
    out[out.size() - 2].second = out.back().second;
    out.pop_back();
  }
}

std::vector<std::pair<int, int>> Windows(const HabitStudyOptions& o) {
  std::vector<std::pair<int, int>> out;
  AddWindows(1, o.change_at > 0 ? o.change_at - 1 : o.searches, out);
  if (o.change_at > 0) AddWindows(o.change_at, o.searches, out);
  return out;
}

// Searches after the change until `method`'s mean over three searches is within 10 % of the
// oracle's; -1 when it never is.
int Recovery(const std::vector<double>& method, const std::vector<double>& oracle, int change_at) {
  for (int s = change_at; s + 2 <= static_cast<int>(method.size()); ++s) {
    if (Window(method, s, s + 2) <= 1.1 * Window(oracle, s, s + 2)) return s - change_at;
  }
  return -1;
}

}  // namespace

namespace {

using Means = std::array<std::vector<double>, kMethods>;

// The report's first paragraph: what was run, with which settings.
std::string HabitSettings(const HabitStudy& study, const HabitStudyOptions& options) {
  return std::to_string(study.objects) + " objects in " + std::to_string(study.homes) +
         " generated homes (seed " + std::to_string(options.seed) + "; " +
         std::to_string(study.skipped_homes) + " homes outside 3-" +
         std::to_string(options.max_locations) + " reachable locations skipped), " +
         std::to_string(options.searches) +
         " searches each, one a day; habits change before "
         "search " +
         std::to_string(options.change_at) + ", somewhere new " +
         Fixed(100 * options.new_place, 0) + " % of days; detector " +
         Fixed(options.detector.detection, 2) + "; learning: half-life " +
         Fixed(options.learning.half_life_s / kDay, 1) + " days, prior strength " +
         Fixed(options.learning.prior_strength, 1) + ", recency " +
         Fixed(options.learning.recency, 2) + " halving in " +
         Fixed(options.learning.recency_half_life_s / kDay, 1) +
         " days. Mean time to find, s (travel at " + Fixed(options.speed_mps, 1) +
         " m/s and step-by-step search times):\n\n";
}

// The mean time to find of each method, window by window.
std::string HabitTable(const Means& mean, const HabitStudyOptions& options) {
  std::string out =
      "| searches | annotated | learned | last seen first | oracle | learned / oracle | "
      "learned vs annotated |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [a, b] : Windows(options)) {
    const double an = Window(mean[kAnnotated], a, b), le = Window(mean[kLearned], a, b);
    const double ls = Window(mean[kLastSeenFirst], a, b), orc = Window(mean[kOracle], a, b);
    out += "| " + std::to_string(a) + "-" + std::to_string(b) + " | " + Fixed(an, 1) + " | " +
           Fixed(le, 1) + " | " + Fixed(ls, 1) + " | " + Fixed(orc, 1) + " | " +
           Fixed(le / orc, 3) + " | " + Fixed(100 * (1 - le / an), 1) + " % faster |\n";
  }
  return out;
}

// Against the targets once learning has settled, and how soon each method recovers after the
// habits change.
std::string HabitVerdict(const Means& mean, const HabitStudyOptions& options) {
  const int settled_to = options.change_at > 0 ? options.change_at - 1 : options.searches;
  const double le = Window(mean[kLearned], 21, settled_to);
  const double orc = Window(mean[kOracle], 21, settled_to);
  const double an = Window(mean[kAnnotated], 21, settled_to);
  std::string out =
      "\nAfter 20 searches (searches 21-" + std::to_string(settled_to) + "): learned / oracle " +
      Fixed(le / orc, 3) + " (target at most 1.10), learned " + Fixed(100 * (1 - le / an), 1) +
      " % faster than annotated (target at least 30 %); the oracle, the most any prior can give, "
      "is " +
      Fixed(100 * (1 - orc / an), 1) + " % faster than annotated.\n";
  if (options.change_at > 0) {
    const auto said = [](int r) {
      return r < 0 ? std::string("does not come within 10 % of the oracle")
                   : "is within 10 % of the oracle " + std::to_string(r) + " searches after it";
    };
    out += "After the habits change (search " + std::to_string(options.change_at) + "), learned " +
           said(Recovery(mean[kLearned], mean[kOracle], options.change_at)) + "; last seen first " +
           said(Recovery(mean[kLastSeenFirst], mean[kOracle], options.change_at)) +
           " (means over three searches).\n";
  }
  return out;
}

std::string HabitPlot(const HabitStudy& study, const Means& mean, const HabitStudyOptions& options,
                      const std::string& plot_path) {
  std::vector<LineSeries> series;
  for (int m = 0; m < kMethods; ++m) series.push_back({HabitMethodName(m), mean[m]});
  LinePlotOptions plot;
  plot.title = "Mean time to find, " + std::to_string(study.objects) + " objects in " +
               std::to_string(study.homes) + " homes";
  plot.x_label = "search (one a day; the habits change at the grey line)";
  plot.y_label = "time to find (s)";
  plot.marker_x = options.change_at;
  const std::string error = DrawLinePlot(series, plot, plot_path);
  return error.empty() ? "\nPlot: " + plot_path + "\n" : "\nNo plot: " + error + "\n";
}

}  // namespace

std::string HabitStudyReport(const HabitStudy& study, const HabitStudyOptions& options,
                             const std::string& plot_path) {
  Means mean;
  for (int m = 0; m < kMethods; ++m) mean[m] = study.Mean(m);
  std::string out = "# Learned priors against habits\n\n" + HabitSettings(study, options) +
                    HabitTable(mean, options) + HabitVerdict(mean, options);
  if (!plot_path.empty()) out += HabitPlot(study, mean, options, plot_path);
  return out;
}

}  // namespace seekd::experiments
