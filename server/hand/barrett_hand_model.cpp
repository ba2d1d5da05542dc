// graspd/server/hand/barrett_hand_model.cpp: loading, validation and the home geometry.
#include "server/hand/barrett_hand_model.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "server/common/check.h"
#include "server/hand/detail/builtin_data.h"

namespace graspd::hand {
namespace {

using nlohmann::json;

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

// ---- Reading the data file -------------------------------------------------------------------

enum class Quantity { kLength, kAngle, kMass };

// Reads the JSON fields of one data file, each error naming the file and the field's path.
class Reader {
 public:
  Reader(std::string_view text, std::string_view origin) : origin_(origin) {
    try {
      root_ = json::parse(text.begin(), text.end());
    } catch (const json::exception& e) {
      Fail("", std::string("not valid JSON: ") + e.what());
    }
    if (!root_.is_object()) Fail("", "the top level must be an object");
  }

  const json& root() const { return root_; }

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    ThrowInvalidArgument("BarrettHandModel: " + origin_ + (path.empty() ? "" : ": " + path) + ": " +
                         what);
  }

  const json& Object(const json& parent, const std::string& key, const std::string& path) const {
    const std::string here = Join(path, key);
    if (!parent.contains(key)) Fail(here, "missing");
    const json& v = parent.at(key);
    if (!v.is_object()) Fail(here, "must be an object");
    return v;
  }

  std::string String(const json& parent, const std::string& key, const std::string& path,
                     const std::string& fallback) const {
    if (!parent.contains(key)) return fallback;
    const json& v = parent.at(key);
    if (!v.is_string()) Fail(Join(path, key), "must be a string");
    return v.get<std::string>();
  }

  // A plain number (a ratio or a count).
  double Plain(const json& parent, const std::string& key, const std::string& path) const {
    const std::string here = Join(path, key);
    if (!parent.contains(key)) Fail(here, "missing");
    const json& v = parent.at(key);
    if (!v.is_number()) Fail(here, "must be a number");
    return Finite(v.get<double>(), here);
  }

  // {"value": v, "unit": u}, converted to SI.
  double Physical(const json& parent, const std::string& key, const std::string& path,
                  Quantity quantity) const {
    const std::string here = Join(path, key);
    if (!parent.contains(key)) Fail(here, "missing");
    const json& q = parent.at(key);
    if (!q.is_object() || !q.contains("value") || !q.contains("unit")) {
      Fail(here, "must be an object {\"value\": number, \"unit\": string}");
    }
    if (!q.at("value").is_number()) Fail(here + ".value", "must be a number");
    if (!q.at("unit").is_string()) Fail(here + ".unit", "must be a string");
    const double value = Finite(q.at("value").get<double>(), here + ".value");
    const std::string unit = q.at("unit").get<std::string>();
    switch (quantity) {
      case Quantity::kLength:
        if (unit == "m") return value;
        if (unit == "mm") return value / 1000.0;
        Fail(here, "unit '" + unit + "' is not a length unit (m, mm)");
      case Quantity::kAngle:
        if (unit == "rad") return value;
        if (unit == "deg") return value * (M_PI / 180.0);
        Fail(here, "unit '" + unit + "' is not an angle unit (rad, deg)");
      case Quantity::kMass:
        if (unit == "kg") return value;
        if (unit == "g") return value / 1000.0;
        Fail(here, "unit '" + unit + "' is not a mass unit (kg, g)");
    }
    Fail(here, "unknown quantity");
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  double Finite(double v, const std::string& path) const {
    if (!std::isfinite(v)) Fail(path, "must be finite");
    return v;
  }

  std::string origin_;
  json root_;
};

std::vector<std::string> PresetNames(const Reader& reader) {
  const json& presets = reader.Object(reader.root(), "presets", "");
  std::vector<std::string> names;
  for (auto it = presets.begin(); it != presets.end(); ++it)
    names.push_back(it.key());
  return names;
}

BarrettHandParameters ReadParameters(const Reader& reader, std::string_view preset_name) {
  const json& root = reader.root();
  const json& presets = reader.Object(root, "presets", "");
  const std::string name(preset_name);
  if (!presets.contains(name)) {
    std::string known;
    for (const std::string& n : PresetNames(reader))
      known += (known.empty() ? "" : ", ") + n;
    reader.Fail("presets", "unknown preset '" + name + "' (known: " + known + ")");
  }
  const std::string pp = "presets." + name;
  const json& preset = reader.Object(presets, name, "presets");

  BarrettHandParameters p;
  p.preset = name;
  p.description = reader.String(preset, "description", pp, "");
  KinematicParameters& k = p.kinematics;
  k.aw = reader.Physical(preset, "Aw", pp, Quantity::kLength);
  k.a1 = reader.Physical(preset, "A1", pp, Quantity::kLength);
  k.a2 = reader.Physical(preset, "A2", pp, Quantity::kLength);
  k.a3 = reader.Physical(preset, "A3", pp, Quantity::kLength);
  k.d3 = reader.Physical(preset, "D3", pp, Quantity::kLength);
  k.dw = reader.Physical(preset, "Dw", pp, Quantity::kLength);
  k.phi2 = reader.Physical(preset, "Phi2", pp, Quantity::kAngle);
  k.phi3 = reader.Physical(preset, "Phi3", pp, Quantity::kAngle);

  const json& limits = reader.Object(root, "joint_limits", "");
  auto range = [&](const char* joint, double& lower, double& upper) {
    const std::string path = std::string("joint_limits.") + joint;
    const json& j = reader.Object(limits, joint, "joint_limits");
    lower = reader.Physical(j, "lower", path, Quantity::kAngle);
    upper = reader.Physical(j, "upper", path, Quantity::kAngle);
  };
  range("spread", p.limits.spread_lower, p.limits.spread_upper);
  range("proximal", p.limits.proximal_lower, p.limits.proximal_upper);
  range("distal", p.limits.distal_lower, p.limits.distal_upper);

  const json& drive = reader.Object(root, "drivetrain", "");
  p.drivetrain.spread_ratio = reader.Plain(drive, "spread_ratio", "drivetrain");
  p.drivetrain.proximal_ratio = reader.Plain(drive, "proximal_ratio", "drivetrain");
  p.drivetrain.distal_drive_ratio = reader.Plain(drive, "distal_drive_ratio", "drivetrain");

  const json& encoders = reader.Object(root, "encoders", "");
  p.encoders.bh8_262_counts_per_revolution =
      reader.Plain(reader.Object(encoders, "bh8_262", "encoders"), "counts_per_motor_revolution",
                   "encoders.bh8_262");
  p.encoders.bh8_280_282_counts_per_revolution =
      reader.Plain(reader.Object(encoders, "bh8_280_282", "encoders"),
                   "counts_per_motor_revolution", "encoders.bh8_280_282");

  const json& bodies = reader.Object(root, "bodies", "");
  HandBodies& b = p.bodies;
  b.palm_radius = reader.Physical(bodies, "palm_radius", "bodies", Quantity::kLength);
  // A preset may carry its own base mass (the BH8-280 base is heavier than the 282's).
  b.palm_mass = preset.contains("palm_mass")
                    ? reader.Physical(preset, "palm_mass", pp, Quantity::kMass)
                    : reader.Physical(bodies, "palm_mass", "bodies", Quantity::kMass);
  b.finger_mass = reader.Physical(bodies, "finger_mass", "bodies", Quantity::kMass);
  auto link = [&](const char* key, LinkBody& out) {
    const std::string path = std::string("bodies.") + key;
    const json& l = reader.Object(bodies, key, "bodies");
    out.mass = reader.Physical(l, "mass", path, Quantity::kMass);
    out.length = reader.Physical(l, "length", path, Quantity::kLength);
    out.width = reader.Physical(l, "width", path, Quantity::kLength);
    out.thickness = reader.Physical(l, "thickness", path, Quantity::kLength);
  };
  link("knuckle", b.knuckle);
  link("proximal_link", b.proximal_link);
  link("distal_link", b.distal_link);
  return p;
}

// ---- Validation ------------------------------------------------------------------------------

void Validate(const BarrettHandParameters& p) {
  const std::string who = "BarrettHandModel (preset '" + p.preset + "'): ";
  auto finite = [&](double v, const char* name) {
    GRASPD_CHECK_ARG(std::isfinite(v), who + name + " must be finite (got " + Number(v) + ")");
  };
  auto positive = [&](double v, const char* name, const char* unit) {
    finite(v, name);
    GRASPD_CHECK_ARG(v > 0.0, who + name + " must be > 0 (got " + Number(v) + " " + unit + ")");
  };
  auto non_negative = [&](double v, const char* name, const char* unit) {
    finite(v, name);
    GRASPD_CHECK_ARG(v >= 0.0, who + name + " must be >= 0 (got " + Number(v) + " " + unit + ")");
  };
  const KinematicParameters& k = p.kinematics;
  non_negative(k.aw, "Aw", "m");
  positive(k.a1, "A1", "m");
  positive(k.a2, "A2", "m");
  positive(k.a3, "A3", "m");
  non_negative(k.d3, "D3", "m");
  finite(k.dw, "Dw");
  finite(k.phi2, "Phi2");
  finite(k.phi3, "Phi3");

  auto range = [&](double lower, double upper, const char* name) {
    finite(lower, name);
    finite(upper, name);
    GRASPD_CHECK_ARG(lower < upper, who + name + " limits need lower < upper (got " +
                                        Number(lower) + " .. " + Number(upper) + " rad)");
  };
  range(p.limits.spread_lower, p.limits.spread_upper, "spread");
  range(p.limits.proximal_lower, p.limits.proximal_upper, "proximal");
  range(p.limits.distal_lower, p.limits.distal_upper, "distal");

  positive(p.drivetrain.spread_ratio, "spread_ratio", "");
  positive(p.drivetrain.proximal_ratio, "proximal_ratio", "");
  positive(p.drivetrain.distal_drive_ratio, "distal_drive_ratio", "");
  GRASPD_CHECK_ARG(p.drivetrain.proximal_ratio > p.drivetrain.distal_drive_ratio,
                   who +
                       "proximal_ratio must exceed distal_drive_ratio, or the coupled distal "
                       "joint would not close (got " +
                       Number(p.drivetrain.proximal_ratio) + " and " +
                       Number(p.drivetrain.distal_drive_ratio) + ")");
  positive(p.encoders.bh8_262_counts_per_revolution, "encoders.bh8_262", "counts");
  positive(p.encoders.bh8_280_282_counts_per_revolution, "encoders.bh8_280_282", "counts");

  const HandBodies& b = p.bodies;
  non_negative(b.palm_radius, "palm_radius", "m");
  non_negative(b.palm_mass, "palm_mass", "kg");
  non_negative(b.finger_mass, "finger_mass", "kg");
  for (const LinkBody* l : {&b.knuckle, &b.proximal_link, &b.distal_link}) {
    non_negative(l->mass, "link mass", "kg");
    non_negative(l->length, "link length", "m");
    non_negative(l->width, "link width", "m");
    non_negative(l->thickness, "link thickness", "m");
  }
}

// ---- Home geometry (paper eqs. 21-31) ----------------------------------------------------------

FingerGeometry BuildFinger(const KinematicParameters& k, Finger finger) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  FingerGeometry g;
  g.finger = finger;
  switch (finger) {
    case Finger::kF1:
      g.has_spread = true;
      g.spread_point = {-k.aw, 0.0, k.dw};
      g.spread_direction = -z;  // positive spread turns F1 clockwise seen from +Z
      g.radial = -Eigen::Vector3d::UnitY();
      break;
    case Finger::kF2:
      g.has_spread = true;
      g.spread_point = {k.aw, 0.0, k.dw};
      g.spread_direction = z;  // the mirror of F1: counter-clockwise
      g.radial = -Eigen::Vector3d::UnitY();
      break;
    case Finger::kF3:
      g.has_spread = false;
      g.spread_point = {0.0, 0.0, k.dw};
      g.radial = Eigen::Vector3d::UnitY();
      break;
  }
  // Closing turns the radial direction toward +Z: right-handed about u x Z.
  g.joint_axis = g.radial.cross(z);

  // Eqs. 21-23: the totally extended finger, and its fingertip D3 toward the grasp side (+Z
  // while the finger lies flat).
  const Eigen::Vector3d& a = g.spread_point;
  const Eigen::Vector3d& u = g.radial;
  const Eigen::Vector3d x1o = a + k.a1 * u;
  const Eigen::Vector3d x2o = a + (k.a1 + k.a2) * u;
  const Eigen::Vector3d x3o = a + (k.a1 + k.a2 + k.a3) * u;
  const Eigen::Vector3d tip_o = x3o + k.d3 * z;

  // Eqs. 24-26: the axis lines, oriented for right-handed positive angles.
  if (g.has_spread) g.spread_axis = cga::Line::Through(a, g.spread_direction);
  g.proximal_axis = cga::Line::Through(x1o, g.joint_axis);
  g.extended_distal_axis = cga::Line::Through(x2o, g.joint_axis);

  // Eqs. 27-31: the home motors and the home pose. (M2o M3o)(x) = M2o(M3o(x)).
  g.home_proximal = cga::Motor::Rotation(g.proximal_axis, k.phi2);
  g.home_distal = cga::Motor::Rotation(g.extended_distal_axis, k.phi3);
  const cga::Motor home_23 = g.home_proximal * g.home_distal;
  g.extended_distal_joint = cga::Point::FromEuclidean(x2o);
  g.extended_distal_link_end = cga::Point::FromEuclidean(x3o);
  g.extended_fingertip = cga::Point::FromEuclidean(tip_o);
  g.proximal_joint = cga::Point::FromEuclidean(x1o);
  g.distal_joint = g.home_proximal(g.extended_distal_joint);
  g.distal_link_end = home_23(g.extended_distal_link_end);
  g.fingertip = home_23(g.extended_fingertip);
  g.distal_axis = g.home_proximal(g.extended_distal_axis);

  // The lines as elements of the motor algebra, multiplied once.
  auto as_even = [](const cga::Line& l) {
    return cga::Motor::FromParts(l.euclidean_part(), l.infinity_part());
  };
  g.product_23 = as_even(g.proximal_axis) * as_even(g.distal_axis);
  if (g.has_spread) {
    g.product_12 = as_even(g.spread_axis) * as_even(g.proximal_axis);
    g.product_13 = as_even(g.spread_axis) * as_even(g.distal_axis);
    g.product_123 = g.product_12 * as_even(g.distal_axis);
  }

  g.proximal_from_spread = x1o - a;
  g.distal_from_proximal = g.distal_joint.Euclidean() - x1o;
  g.link_end_from_distal = g.distal_link_end.Euclidean() - g.distal_joint.Euclidean();
  g.fingertip_from_distal = g.fingertip.Euclidean() - g.distal_joint.Euclidean();
  if (g.has_spread) {
    g.proximal_from_spread_turned = g.spread_direction.cross(g.proximal_from_spread);
    g.joint_axis_turned = g.spread_direction.cross(g.joint_axis);
    GRASPD_INVARIANT(std::fabs(g.spread_direction.dot(g.proximal_from_spread)) <= 1e-15 &&
                         std::fabs(g.spread_direction.dot(g.joint_axis)) <= 1e-15,
                     "the spread turns vectors perpendicular to its axis");
  }

  // The fingertip frame T of the extended finger: x_T = u, y_T = -w, z_T = +Z.
  Eigen::Matrix3d r_extended;
  r_extended.col(0) = u;
  r_extended.col(1) = -g.joint_axis;
  r_extended.col(2) = z;
  g.fingertip_frame = home_23 * cga::Motor::FromRotationTranslation(r_extended, tip_o);
  return g;
}

}  // namespace

std::string_view FingerName(Finger finger) {
  switch (finger) {
    case Finger::kF1:
      return "F1";
    case Finger::kF2:
      return "F2";
    case Finger::kF3:
      return "F3";
  }
  return "F?";
}

BarrettHandModel::BarrettHandModel(const BarrettHandParameters& parameters)
    : parameters_(parameters) {
  for (Finger f : kFingers)
    fingers_[Index(f)] = BuildFinger(parameters_.kinematics, f);
}

BarrettHandModel BarrettHandModel::FromParameters(const BarrettHandParameters& parameters) {
  Validate(parameters);
  return BarrettHandModel(parameters);
}

BarrettHandModel BarrettHandModel::FromJson(std::string_view json_text, std::string_view preset,
                                            std::string_view origin) {
  const Reader reader(json_text, origin);
  return FromParameters(ReadParameters(reader, preset));
}

BarrettHandModel BarrettHandModel::FromFile(const std::filesystem::path& path,
                                            std::string_view preset) {
  std::ifstream in(path, std::ios::binary);
  GRASPD_CHECK_ARG(static_cast<bool>(in),
                   "BarrettHandModel: cannot read the data file " + path.string());
  // Sized read: istreambuf_iterator trips GCC 12's -Wnull-dereference inside <streambuf>.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  GRASPD_CHECK_ARG(size >= 0, "BarrettHandModel: cannot read the data file " + path.string());
  std::string text(static_cast<std::size_t>(size), '\0');
  in.seekg(0, std::ios::beg);
  in.read(text.data(), size);
  GRASPD_CHECK_ARG(static_cast<bool>(in),
                   "BarrettHandModel: cannot read the data file " + path.string());
  return FromJson(text, preset, path.string());
}

BarrettHandModel BarrettHandModel::Builtin(std::string_view preset) {
  return FromJson(BuiltinJson(), preset, "built-in barrett_bh8.json");
}

std::vector<std::string> BarrettHandModel::Presets(std::string_view json_text,
                                                   std::string_view origin) {
  return PresetNames(Reader(json_text, origin));
}

std::vector<std::string> BarrettHandModel::BuiltinPresets() {
  return Presets(BuiltinJson(), "built-in barrett_bh8.json");
}

std::string_view BarrettHandModel::BuiltinJson() {
  return detail::BuiltinHandDataJson();
}

}  // namespace graspd::hand
