#pragma once
// FNV-1a, 64 bits (Fowler, Noll, Vo): the one hash of the inputs a sweep or a tune records
// (sweep.json's inputs_hash, checkpoint.toml's [run] inputs) and of the exact centroid's
// piece signatures (fuzzy/exact.cpp).
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace ridelab {

struct Fnv1a64 {
  static constexpr std::uint64_t kOffsetBasis = 14695981039346656037ull;
  static constexpr std::uint64_t kPrime = 1099511628211ull;
  /// The basis tune's checkpoints and exact.cpp's signatures have always started from (the
  /// standard one with its last digit lost): kept so that checkpoint.toml's hashes of the same
  /// files stay the same, and a checkpoint written before still resumes.
  static constexpr std::uint64_t kLegacyBasis = 1469598103934665603ull;

  std::uint64_t h = kOffsetBasis;

  constexpr Fnv1a64() = default;
  constexpr explicit Fnv1a64(std::uint64_t basis) : h(basis) {}

  /// Each byte of `bytes`, in order.
  constexpr Fnv1a64& mix(std::string_view bytes) {
    for (const char ch : bytes) {
      h ^= static_cast<unsigned char>(ch);
      h *= kPrime;
    }
    return *this;
  }
  /// One step with all 64 bits of `bits` in place of a byte (exact.cpp's signatures).
  constexpr Fnv1a64& mix_bits(std::uint64_t bits) {
    h = (h ^ bits) * kPrime;
    return *this;
  }
  constexpr std::uint64_t value() const { return h; }
  /// "fnv1a64:" and the value as 16 lowercase hex digits.
  std::string text() const {
    char buf[32];
    std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
    return buf;
  }
};

}  // namespace ridelab
