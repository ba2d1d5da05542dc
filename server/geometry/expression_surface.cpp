#include "server/geometry/expression_surface.h"

#include <muParser.h>

#include <array>
#include <cctype>
#include <cmath>
#include <mutex>
#include <numbers>
#include <set>
#include <vector>

#include "server/common/check.h"
#include "server/geometry/detail/text.h"

namespace graspd::geometry {
namespace {

using detail::FormatNumber;

constexpr std::array<const char*, 3> kComponent{"hx", "hy", "hz"};
constexpr double kMaxParameterValue = 1e6;

const std::string& Text(const ExpressionSurfaceSpec& spec, std::size_t k) {
  return k == 0 ? spec.hx : (k == 1 ? spec.hy : spec.hz);
}

// "expression surface "name": hx = "sin(": "
std::string Where(const ExpressionSurfaceSpec& spec, std::size_t k) {
  return "expression surface \"" + spec.name + "\": " + kComponent[k] + " = \"" + Text(spec, k) +
         "\": ";
}

bool IsIdentifier(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) {
    return false;
  }
  for (const char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

// Names a parameter may not take: the variables, pi, muparser's functions and constants.
const std::set<std::string>& ReservedNames() {
  static const std::set<std::string> names = [] {
    std::set<std::string> out{"s", "t", "pi"};
    const mu::Parser parser;
    for (const auto& [name, unused] : parser.GetFunDef())
      out.insert(name);
    for (const auto& [name, unused] : parser.GetConst())
      out.insert(name);
    return out;
  }();
  return names;
}

std::string KnownNames(const ExpressionSurfaceSpec& spec) {
  std::string out = "s, t, pi";
  for (const auto& [name, value] : spec.parameters)
    out += ", " + name;
  return out;
}

void CheckText(const ExpressionSurfaceSpec& spec, std::size_t k, const ExpressionLimits& limits) {
  const std::string& text = Text(spec, k);
  const std::string where = Where(spec, k);
  GRASPD_CHECK_ARG(text.size() <= limits.max_expression_chars,
                   "expression surface \"" + spec.name + "\": " + kComponent[k] + " has " +
                       std::to_string(text.size()) + " characters, more than " +
                       std::to_string(limits.max_expression_chars));
  bool blank = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    GRASPD_CHECK_ARG(c >= 0x20 && c < 0x7f, "expression surface \"" + spec.name +
                                                "\": " + kComponent[k] +
                                                " has a character that is not printable ASCII "
                                                "at position " +
                                                std::to_string(i));
    GRASPD_CHECK_ARG(c != '"',
                     where + "strings are not allowed (position " + std::to_string(i) + ")");
    if (c == '=') {
      const char before = i > 0 ? text[i - 1] : ' ';
      const char after = i + 1 < text.size() ? text[i + 1] : ' ';
      const bool comparison =
          before == '<' || before == '>' || before == '!' || before == '=' || after == '=';
      GRASPD_CHECK_ARG(comparison, where + "assignment is not allowed (\"=\" at position " +
                                       std::to_string(i) + "; use \"==\" to compare)");
    }
    if (std::isspace(c) == 0) blank = false;
  }
  GRASPD_CHECK_ARG(!blank,
                   "expression surface \"" + spec.name + "\": " + kComponent[k] + " is empty");
}

// One parser per component, bound to this evaluator's own s and t.
struct Evaluator {
  double s = 0.0;
  double t = 0.0;
  std::array<mu::Parser, 3> parsers;

  explicit Evaluator(const ExpressionSurfaceSpec& spec) {
    for (std::size_t k = 0; k < 3; ++k) {
      mu::Parser& p = parsers[k];
      p.DefineVar("s", &s);
      p.DefineVar("t", &t);
      p.DefineConst("pi", std::numbers::pi);
      for (const auto& [name, value] : spec.parameters)
        p.DefineConst(name, value);
      p.SetExpr(Text(spec, k));
    }
  }
  Eigen::Vector3d Evaluate(double s_value, double t_value) {
    s = s_value;
    t = t_value;
    return {parsers[0].Eval(), parsers[1].Eval(), parsers[2].Eval()};
  }
};

}  // namespace

class ExpressionSurface::EvaluatorPool {
 public:
  explicit EvaluatorPool(const ExpressionSurfaceSpec& spec) : spec_(spec) {}

  // Borrows an evaluator for the lifetime of the lease.
  class Lease {
   public:
    explicit Lease(EvaluatorPool& pool) : pool_(pool), evaluator_(pool.Take()) {}
    ~Lease() { pool_.Give(std::move(evaluator_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Evaluator& operator*() { return *evaluator_; }

   private:
    EvaluatorPool& pool_;
    std::unique_ptr<Evaluator> evaluator_;
  };

 private:
  std::unique_ptr<Evaluator> Take() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<Evaluator> e = std::move(free_.back());
        free_.pop_back();
        return e;
      }
    }
    return std::make_unique<Evaluator>(spec_);  // outside the lock: parsing takes a while
  }
  void Give(std::unique_ptr<Evaluator> e) {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(e));
  }

  const ExpressionSurfaceSpec& spec_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Evaluator>> free_;
};

ExpressionSurface::ExpressionSurface(ExpressionSurfaceSpec spec)
    : ParametricSurface(spec.name, SurfaceTraits{}),
      spec_(std::move(spec)),
      pool_(std::make_unique<EvaluatorPool>(spec_)) {}

ExpressionSurface::~ExpressionSurface() = default;

Eigen::Vector3d ExpressionSurface::Position(double s, double t) const {
  EvaluatorPool::Lease lease(*pool_);
  return (*lease).Evaluate(std::clamp(s, 0.0, 1.0), std::clamp(t, 0.0, 1.0));
}

SurfaceFrame ExpressionSurface::Frame(double s, double t) const {
  return FiniteDifferenceFrame(*this, s, t);
}

std::shared_ptr<const ExpressionSurface> ExpressionSurface::Create(
    const ExpressionSurfaceSpec& spec, const ExpressionLimits& limits) {
  GRASPD_CHECK_ARG(!spec.name.empty() && spec.name.size() <= 128,
                   "expression surface: the name must have 1 to 128 characters");
  GRASPD_CHECK_ARG(limits.grid_points >= 2 && limits.grid_points <= 1025,
                   "ExpressionLimits.grid_points must be in [2, 1025]");
  GRASPD_CHECK_ARG(limits.scattered_points >= 0 && limits.scattered_points <= 1'000'000,
                   "ExpressionLimits.scattered_points must be in [0, 1000000]");
  const std::string head = "expression surface \"" + spec.name + "\": ";
  GRASPD_CHECK_ARG(spec.parameters.size() <= limits.max_parameters,
                   head + std::to_string(spec.parameters.size()) + " parameters, more than " +
                       std::to_string(limits.max_parameters));
  for (const auto& [name, value] : spec.parameters) {
    GRASPD_CHECK_ARG(IsIdentifier(name) && name.size() <= 64,
                     head + "parameter name \"" + name +
                         "\" must be a letter or _ followed by letters, digits or _ (at most 64)");
    GRASPD_CHECK_ARG(ReservedNames().count(name) == 0,
                     head + "parameter name \"" + name +
                         "\" is reserved (a variable, constant or function name)");
    GRASPD_CHECK_ARG(std::isfinite(value) && std::abs(value) <= kMaxParameterValue,
                     head + "parameter " + name + " = " + FormatNumber(value) +
                         " must be finite with |value| <= " + FormatNumber(kMaxParameterValue));
  }
  for (std::size_t k = 0; k < 3; ++k)
    CheckText(spec, k, limits);

  // Parse each component on its own so an error names the right one.
  std::unique_ptr<Evaluator> probe;
  try {
    probe = std::make_unique<Evaluator>(spec);
  } catch (const mu::ParserError& e) {
    ThrowInvalidArgument(head + "cannot define the variables: " + e.GetMsg());
  }
  for (std::size_t k = 0; k < 3; ++k) {
    mu::Parser& parser = probe->parsers[k];
    try {
      probe->s = 0.5;
      probe->t = 0.5;
      parser.Eval();
    } catch (const mu::ParserError& e) {
      const std::string token = e.GetToken();
      if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN && !token.empty() &&
          (std::isalpha(static_cast<unsigned char>(token[0])) || token[0] == '_')) {
        std::size_t n = 0;
        while (n < token.size() &&
               (std::isalnum(static_cast<unsigned char>(token[n])) || token[n] == '_')) {
          ++n;
        }
        ThrowInvalidArgument(Where(spec, k) + "unknown variable or function \"" +
                             token.substr(0, n) + "\" at position " + std::to_string(e.GetPos()) +
                             " (known names: " + KnownNames(spec) + ")");
      }
      ThrowInvalidArgument(Where(spec, k) + "syntax error: " + e.GetMsg());
    }
    GRASPD_CHECK_ARG(parser.GetNumResults() == 1,
                     Where(spec, k) + "gives " + std::to_string(parser.GetNumResults()) +
                         " values (a comma separates expressions); give exactly one");
  }

  // Finite, and of a sane size, on a grid (edges and corners included) and on scattered points
  // between its rows, where a grid alone can miss a spike: "(abs(sin(16*pi*s)) > 0.5) ? 1e4 : 0"
  // is 0 at every s = i/16 and 10 km wide between them.
  Aabb box;
  const auto check = [&](double s, double t) {
    const Eigen::Vector3d p = probe->Evaluate(s, t);
    for (std::size_t k = 0; k < 3; ++k) {
      const double v = p[static_cast<Eigen::Index>(k)];
      GRASPD_CHECK_ARG(std::isfinite(v), Where(spec, k) + "is not finite (" + FormatNumber(v) +
                                             ") at (s, t) = (" + FormatNumber(s) + ", " +
                                             FormatNumber(t) + ")");
      GRASPD_CHECK_ARG(
          std::abs(v) <= limits.max_abs_coordinate_m,
          Where(spec, k) + "is " + FormatNumber(v) + " m at (s, t) = (" + FormatNumber(s) + ", " +
              FormatNumber(t) +
              "), beyond max_abs_coordinate_m = " + FormatNumber(limits.max_abs_coordinate_m));
    }
    box.Extend(p);
  };
  const int n = limits.grid_points;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      check(static_cast<double>(i) / (n - 1), static_cast<double>(j) / (n - 1));
  }
  // The R2 sequence (Roberts 2018): steps of 1/g and 1/g^2, g the plastic number, fill the
  // square evenly at every count and share no period with any grid of rational spacing.
  constexpr double kPlastic = 1.324717957244746;
  double s_r2 = 0.5, t_r2 = 0.5;
  for (int i = 0; i < limits.scattered_points; ++i) {
    s_r2 = std::fmod(s_r2 + 1.0 / kPlastic, 1.0);
    t_r2 = std::fmod(t_r2 + 1.0 / (kPlastic * kPlastic), 1.0);
    check(s_r2, t_r2);
  }
  const double extent = box.extent().maxCoeff();
  GRASPD_CHECK_ARG(extent <= limits.max_extent_m,
                   head + "the surface is " + FormatNumber(extent) +
                       " m across (largest bounding-box side), more than max_extent_m = " +
                       FormatNumber(limits.max_extent_m) + " m");
  GRASPD_CHECK_ARG(extent == 0.0 || extent >= limits.min_extent_m,
                   head + "the surface is only " + FormatNumber(extent) +
                       " m across, less than min_extent_m = " + FormatNumber(limits.min_extent_m) +
                       " m (a constant H is a particle)");

  std::shared_ptr<ExpressionSurface> surface(new ExpressionSurface(spec));

  const DetectedTopology topology = DetectTopology(*surface);
  SurfaceTraits traits;
  traits.closure = topology.closure;
  traits.periodic_s = topology.periodic_s;
  traits.periodic_t = topology.periodic_t;
  surface->set_traits(traits);
  if (traits.closure == SurfaceClosure::kClosed) {
    const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*surface, {16, 4});
    const double volume = integrals.solid.measure;
    if (std::abs(volume) <= 1e-9 * extent * extent * extent) {
      traits.closure = SurfaceClosure::kOpen;  // glued but encloses nothing (e.g. flattened)
    } else if (volume < 0.0) {
      traits.orientation = -1;
    }
  }
  if (traits.closure == SurfaceClosure::kOpen) {
    // Away from the centre on average; |PaperNormal| already weighs by area.
    const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*surface, {8, 4});
    double outward = 0.0;
    for (int i = 0; i < 16; ++i) {
      for (int j = 0; j < 16; ++j) {
        const double s = (i + 0.5) / 16.0, t = (j + 0.5) / 16.0;
        outward +=
            (surface->Position(s, t) - integrals.paper_centre).dot(surface->PaperNormal(s, t));
      }
    }
    const double scale = integrals.surface.measure * extent;
    traits.orientation = outward < -1e-9 * scale * 256.0 ? -1 : 1;
  }
  surface->set_traits(traits);
  return surface;
}

}  // namespace graspd::geometry
