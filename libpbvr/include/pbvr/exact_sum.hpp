// pbvr: an exact, order-independent sum of non-negative doubles.
//
// The budget's V_grid (the total cell volume) must come out bit for bit the
// same whether one process sums all cells or several processes sum their
// subdomains and add the partial sums (pbvr/mpi.hpp): a floating-point sum
// depends on its order, this one does not. Every non-negative finite double
// is an integer multiple of 2^-1074 below 2^1024, so the sum is kept as one
// fixed-point integer of kLimbs 64-bit words (2098 bits of range and 78 of
// headroom for carries), and value() rounds it to the nearest double (ties
// to even) once.
#pragma once

#include <array>
#include <cstdint>

namespace pbvr {

class ExactSum {
 public:
  static constexpr int kLimbs = 34;
  using Limbs = std::array<std::uint64_t, kLimbs>;

  /// Adds `value`; throws InvalidArgumentError unless it is finite and >= 0.
  void add(double value);
  /// Adds another sum (a subdomain's): exact, in any order.
  void add(const ExactSum& other);
  /// The sum rounded to the nearest double (infinity beyond the largest).
  double value() const;

  /// The integer in units of 2^-1074, least significant word first: what
  /// processes exchange to add their sums.
  const Limbs& limbs() const { return limbs_; }
  static ExactSum fromLimbs(const Limbs& limbs);

 private:
  void addAt(int limb, std::uint64_t value);
  Limbs limbs_{};
};

}  // namespace pbvr
