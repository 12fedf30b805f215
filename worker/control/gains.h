// MRAC gains and their genome (paper §V, SPEC 2). The control law (eq. 13) is
//   tau = Kp ε + Kv ε̇ + Mp θd + Mv θ̇d + Ma θ̈d,
// with gains Kp(t) = Kp(0) + α ∫ r εᵀ dt, Kv(t) = Kv(0) + β ∫ r ε̇ᵀ dt, Mp(t) = Mp(0) + γ ∫ r θdᵀ
// dt, Mv(t) = Mv(0) + δ ∫ r θ̇dᵀ dt, Ma(t) = Ma(0) + μ ∫ r θ̈dᵀ dt (eq. 26, Seraji's decentralized
// MRAC). The genome holds the initial gains and the five rates: the diagonal parameterization has
// 35 genes (Kp(0)[6], Kv(0)[6], Mp(0)[6], Mv(0)[6], Ma(0)[6], α, β, γ, δ, μ), the full one 185 (the
// five 6×6 matrices row-major, then α…μ).
// Units: Kp N·m/rad, Kv N·m·s/rad, Mp N·m/rad, Mv N·m·s/rad, Ma kg·m² (N·m·s²/rad); the rates make
// the integral terms in the same units as the gains they adapt.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "worker/robot/types.h"

namespace pumatune::control {

using robot::Matrix6;
using robot::Vector6;

enum class Parameterization { kDiagonal, kFull };

absl::StatusOr<Parameterization> ParseParameterization(absl::string_view name);
std::string ParameterizationName(Parameterization p);

// The five adapted gain matrices, in control-law order.
enum GainIndex { kKp = 0, kKv, kMp, kMv, kMa, kGainCount };
inline constexpr std::array<const char*, kGainCount> kGainNames = {"Kp", "Kv", "Mp", "Mv", "Ma"};
inline constexpr std::array<const char*, kGainCount> kRateNames = {"alpha", "beta", "gamma",
                                                                   "delta", "mu"};

struct MracGains {
  Parameterization parameterization = Parameterization::kDiagonal;
  std::array<Matrix6, kGainCount> initial;  // Kp(0), Kv(0), Mp(0), Mv(0), Ma(0)
  std::array<double, kGainCount> rate{};    // α, β, γ, δ, μ
};

// A gene of the genome: its name, its default search bounds and whether it is searched on a
// log10 scale.
struct Gene {
  std::string name;
  double lo = 0, hi = 0;
  bool log_scale = false;
};

// The genes of a parameterization in genome order, with their default bounds. Names: "Kp1".."Ma6"
// for diagonal entries, "Kp1_2" for row 1, column 2 of a full matrix, then "alpha".."mu".
std::vector<Gene> DefaultGenes(Parameterization p);

int GenomeSize(Parameterization p);

// Gains from a genome of GenomeSize(p) finite values; INVALID_ARGUMENT names the gene otherwise.
absl::StatusOr<MracGains> GainsFromGenome(Parameterization p, absl::Span<const double> genome);
std::vector<double> GenomeFromGains(const MracGains& gains);

// Hand-set gains: per joint Kp = ω² M_ii(q0), Kv = 2ζω M_ii(q0), Ma = M_ii(q0), all else 0, which
// places the decoupled linearised joint at the reference model's poles.
MracGains HandTunedGains(const Matrix6& M_q0, const Vector6& zeta, const Vector6& omega);

}  // namespace pumatune::control
