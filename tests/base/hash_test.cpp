// Fnv1a64 (hash.hpp) against values computed by the three copies it replaced (tune.cpp's
// text_hash, sweep/resume.cpp's identify, exact.cpp's piece signature), so that sweep.json's
// inputs_hash and checkpoint.toml's hashes of the same files stay what they were.
#include "ridelab/hash.hpp"

#include <gtest/gtest.h>

#include <string>

using ridelab::Fnv1a64;

TEST(Hash, StandardBasisAsSweepIdentifyHadIt) {
  EXPECT_EQ(Fnv1a64().text(), "fnv1a64:cbf29ce484222325");  // the published offset basis
  // identify(): each file as its size, ':' and its bytes
  Fnv1a64 h;
  for (const std::string t : {"[simulation]\nduration_s = 1\n", "[System]\nName='x'\n"})
    h.mix(std::to_string(t.size()) + ":").mix(t);
  EXPECT_EQ(h.text(), "fnv1a64:71545d937db1634c");
}

TEST(Hash, LegacyBasisAsTuneTextHashHadIt) {
  EXPECT_EQ(Fnv1a64(Fnv1a64::kLegacyBasis).text(), "fnv1a64:14650fb0739d0383");
  EXPECT_EQ(Fnv1a64(Fnv1a64::kLegacyBasis).mix("a = 1\n").text(), "fnv1a64:079ab7841b8b1bf8");
  EXPECT_EQ(Fnv1a64(Fnv1a64::kLegacyBasis).mix("\xff").text(), "fnv1a64:44bd24d473ccebb4");
  // in pieces as in one: the file read in chunks
  EXPECT_EQ(Fnv1a64(Fnv1a64::kLegacyBasis).mix("a = ").mix("1\n").value(),
            Fnv1a64(Fnv1a64::kLegacyBasis).mix("a = 1\n").value());
}

TEST(Hash, MixBitsAsExactSignatureHadIt) {
  Fnv1a64 h(Fnv1a64::kLegacyBasis);
  for (const std::uint64_t bits : {1u, 0u, 6u, 3u})
    h.mix_bits(bits);
  EXPECT_EQ(h.mix_bits(2).value(), 8724453905391606141ull);
  EXPECT_EQ(Fnv1a64(Fnv1a64::kLegacyBasis).mix_bits(0).value(), 4953163356653287321ull);
}
