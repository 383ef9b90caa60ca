#include "pbvr/exact_sum.hpp"

#include <bit>
#include <cmath>
#include <string>

#include "pbvr/error.hpp"

namespace pbvr {
namespace {

constexpr int kMantissaBits = 52;
constexpr int kMinExponent = -1074;  // the unit of the integer: the smallest subnormal

}  // namespace

void ExactSum::addAt(int limb, std::uint64_t value) {
  for (; value != 0 && limb < kLimbs; ++limb) {
    const std::uint64_t before = limbs_[limb];
    limbs_[limb] = before + value;
    value = limbs_[limb] < before ? 1 : 0;  // the carry
  }
}

void ExactSum::add(double value) {
  if (!(std::isfinite(value) && value >= 0.0))
    throw InvalidArgumentError("an exact sum takes finite values >= 0, not " +
                               std::to_string(value));
  const auto bits = std::bit_cast<std::uint64_t>(value);
  const auto exponent = static_cast<int>(bits >> kMantissaBits);  // sign is 0
  std::uint64_t mantissa = bits & ((1ull << kMantissaBits) - 1);
  // value = mantissa * 2^(exponent - 1075) with the hidden bit, or
  // mantissa * 2^-1074 for a subnormal: the bit index of its lowest bit.
  int shift = 0;
  if (exponent > 0) {
    mantissa |= 1ull << kMantissaBits;
    shift = exponent - 1;
  }
  const int limb = shift / 64, offset = shift % 64;
  addAt(limb, mantissa << offset);
  if (offset != 0) addAt(limb + 1, mantissa >> (64 - offset));
}

void ExactSum::add(const ExactSum& other) {
  std::uint64_t carry = 0;
  for (int k = 0; k < kLimbs; ++k) {
    const std::uint64_t a = limbs_[k], b = other.limbs_[k];
    const std::uint64_t sum = a + b;
    const std::uint64_t total = sum + carry;
    carry = (sum < a ? 1 : 0) + (total < sum ? 1 : 0);
    limbs_[k] = total;
  }
}

double ExactSum::value() const {
  int top = kLimbs - 1;
  while (top >= 0 && limbs_[top] == 0) --top;
  if (top < 0) return 0.0;
  const int highest = 64 * top + 63 - std::countl_zero(limbs_[top]);  // the leading bit's index
  auto bit = [&](int index) { return (limbs_[index / 64] >> (index % 64)) & 1u; };
  if (highest <= kMantissaBits)  // fewer than 54 bits: exact
    return std::ldexp(static_cast<double>(limbs_[0]), kMinExponent);
  // The leading 53 bits, then round to nearest, ties to even, on the bits below.
  const int lowest = highest - kMantissaBits;
  std::uint64_t mantissa = 0;
  for (int index = highest; index >= lowest; --index) mantissa = (mantissa << 1) | bit(index);
  const bool half = bit(lowest - 1) != 0;
  bool below = false;
  for (int index = 0; index < lowest - 1 && !below; ++index) {
    if (index % 64 == 0 && index + 64 <= lowest - 1) {  // whole words at a time
      below = limbs_[index / 64] != 0;
      index += 63;
      continue;
    }
    below = bit(index) != 0;
  }
  if (half && (below || (mantissa & 1u) != 0)) ++mantissa;  // 2^53 is still exact in double
  return std::ldexp(static_cast<double>(mantissa), lowest + kMinExponent);
}

ExactSum ExactSum::fromLimbs(const Limbs& limbs) {
  ExactSum sum;
  sum.limbs_ = limbs;
  return sum;
}

}  // namespace pbvr
