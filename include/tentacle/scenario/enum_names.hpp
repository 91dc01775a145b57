#pragma once
/// \file enum_names.hpp
/// The text form of every enum of the scenario spec: lower snake case, exactly as written in a
/// scenario file (`plant.kind: distributed`) and in the resolved copy. Plain C++, no YAML.
///
/// Each enum E has one table `EnumNames<E>::table` of (value, name) pairs, in declaration order;
/// `enum_name`, `enum_from_name` and `enum_choices` read it. The table is the single source of the
/// names: the YAML reader, the writer and validate() all go through it.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

/// Specialised for every named enum below; `table` lists (value, file name) pairs.
template <class E>
struct EnumNames;

/// True for the enums that have a name table.
template <class E>
concept NamedEnum = requires { EnumNames<E>::table; };

namespace detail {
template <class E, class... N>
constexpr auto enum_table(std::pair<E, N>... entries) {
  return std::array<std::pair<E, std::string_view>, sizeof...(N)>{
      std::pair<E, std::string_view>{entries.first, entries.second}...};
}
}  // namespace detail

template <> struct EnumNames<PlantKind> {
  static constexpr auto table = detail::enum_table(std::pair{PlantKind::kDistributed, "distributed"},
                                                   std::pair{PlantKind::kChain, "chain"});
};
template <> struct EnumNames<BaseCondition> {
  static constexpr auto table = detail::enum_table(std::pair{BaseCondition::kClamped, "clamped"},
                                                   std::pair{BaseCondition::kNeumann, "neumann"});
};
template <> struct EnumNames<GravityModel> {
  static constexpr auto table = detail::enum_table(std::pair{GravityModel::kPaper, "paper"},
                                                   std::pair{GravityModel::kPhysical, "physical"},
                                                   std::pair{GravityModel::kOff, "off"});
};
template <> struct EnumNames<IntegratorScheme> {
  static constexpr auto table = detail::enum_table(std::pair{IntegratorScheme::kArs222, "ars222"},
                                                   std::pair{IntegratorScheme::kSbdf2, "sbdf2"},
                                                   std::pair{IntegratorScheme::kRk4, "rk4"});
};
template <> struct EnumNames<InitialShapeSpec::Kind> {
  using K = InitialShapeSpec::Kind;
  static constexpr auto table =
      detail::enum_table(std::pair{K::kStraight, "straight"}, std::pair{K::kConstantCurvature, "constant_curvature"},
                         std::pair{K::kMode, "mode"}, std::pair{K::kTable, "table"});
};
template <> struct EnumNames<AngleNetworkSpec::Reading> {
  using R = AngleNetworkSpec::Reading;
  static constexpr auto table =
      detail::enum_table(std::pair{R::kIntegral, "integral"}, std::pair{R::kPoint, "point"});
};
template <> struct EnumNames<ControllerKind> {
  static constexpr auto table = detail::enum_table(std::pair{ControllerKind::kNone, "none"},
                                                   std::pair{ControllerKind::kTheorem1, "theorem1"},
                                                   std::pair{ControllerKind::kTheorem2, "theorem2"},
                                                   std::pair{ControllerKind::kExternal, "external"});
};
template <> struct EnumNames<DesiredMode> {
  static constexpr auto table = detail::enum_table(std::pair{DesiredMode::kWsvEquilibrium, "wsv_equilibrium"},
                                                   std::pair{DesiredMode::kLiteral, "literal"},
                                                   std::pair{DesiredMode::kTipEquilibrium, "tip_equilibrium"});
};
template <> struct EnumNames<TauDesired> {
  static constexpr auto table =
      detail::enum_table(std::pair{TauDesired::kPde, "pde"}, std::pair{TauDesired::kReduced, "reduced"},
                         std::pair{TauDesired::kEquilibrium, "equilibrium"});
};
template <> struct EnumNames<ChainActuator> {
  static constexpr auto table = detail::enum_table(std::pair{ChainActuator::kTipCouple, "tip_couple"},
                                                   std::pair{ChainActuator::kTendonIdeal, "tendon_ideal"},
                                                   std::pair{ChainActuator::kTendonMotor, "tendon_motor"});
};
template <> struct EnumNames<WorldObjectSpec::Kind> {
  static constexpr auto table = detail::enum_table(std::pair{WorldObjectSpec::Kind::kPlane, "plane"},
                                                   std::pair{WorldObjectSpec::Kind::kSphere, "sphere"},
                                                   std::pair{WorldObjectSpec::Kind::kCylinder, "cylinder"});
};
template <> struct EnumNames<LoadSpec::Kind> {
  static constexpr auto table = detail::enum_table(std::pair{LoadSpec::Kind::kPoint, "point"},
                                                   std::pair{LoadSpec::Kind::kDistributed, "distributed"});
};
template <> struct EnumNames<ChainJointSprings> {
  static constexpr auto table = detail::enum_table(std::pair{ChainJointSprings::kContinuum, "continuum"},
                                                   std::pair{ChainJointSprings::kGiven, "given"});
};

template <> struct EnumNames<ControlTiming> {
  static constexpr auto table = detail::enum_table(std::pair{ControlTiming::kSampled, "sampled"},
                                                   std::pair{ControlTiming::kContinuous, "continuous"});
};
template <> struct EnumNames<NetworkDomain> {
  static constexpr auto table =
      detail::enum_table(std::pair{NetworkDomain::kActive, "active"}, std::pair{NetworkDomain::kWhole, "whole"});
};
template <> struct EnumNames<TorqueScheduleSpec::Kind> {
  using K = TorqueScheduleSpec::Kind;
  static constexpr auto table =
      detail::enum_table(std::pair{K::kConstant, "constant"}, std::pair{K::kStep, "step"}, std::pair{K::kRamp, "ramp"},
                         std::pair{K::kHold, "hold"});
};
template <> struct EnumNames<TargetShapeSpec::Kind> {
  using K = TargetShapeSpec::Kind;
  static constexpr auto table =
      detail::enum_table(std::pair{K::kConstantCurvature, "constant_curvature"}, std::pair{K::kVertebrae, "vertebrae"},
                         std::pair{K::kTable, "table"});
};

/// The file name of `e` ("?" for a value outside the table, e.g. a cast integer).
template <NamedEnum E>
std::string_view enum_name(E e) {
  for (const auto& [value, name] : EnumNames<E>::table)
    if (value == e) return name;
  return "?";
}

/// The value named `name` (exact, case-sensitive), or nullopt.
template <NamedEnum E>
std::optional<E> enum_from_name(std::string_view name) {
  for (const auto& [value, n] : EnumNames<E>::table)
    if (n == name) return value;
  return std::nullopt;
}

/// The allowed names, comma separated: "clamped, neumann".
template <NamedEnum E>
std::string enum_choices() {
  std::string out;
  for (const auto& entry : EnumNames<E>::table) {
    if (!out.empty()) out += ", ";
    out += entry.second;
  }
  return out;
}

template <> struct EnumNames<RigSpec::SafeState> {
  static constexpr auto table = detail::enum_table(std::pair{RigSpec::SafeState::kZeroCurrent, "zero_current"},
                                                   std::pair{RigSpec::SafeState::kLockAll, "lock_all"},
                                                   std::pair{RigSpec::SafeState::kHoldTorque, "hold_torque"});
};
template <> struct EnumNames<RigSpec::Recovery> {
  static constexpr auto table = detail::enum_table(std::pair{RigSpec::Recovery::kStaySafe, "stay_safe"},
                                                   std::pair{RigSpec::Recovery::kResume, "resume"});
};

}  // namespace tentacle
