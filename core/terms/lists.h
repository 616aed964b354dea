// lists.h: the one list of force terms. the body loop (step/force_stage.cc), the pair loop
// (pair_loop.cc), the registry (model/term_registry.cc), the cut-offs and time scales
// (time_scales.cc) and --explain iterate these lists; a term the scene does not use is
// compiled out of the loops (dispatch() below). adding a term: its header and one entry.
#pragma once

#include <array>
#include <cstddef>
#include <tuple>
#include <utility>

#include "core/terms/contact_normal.h"
#include "core/terms/contact_tangential.h"
#include "core/terms/dipole.h"
#include "core/terms/double_layer.h"
#include "core/terms/gravity_buoyancy.h"
#include "core/terms/magnetic_external.h"
#include "core/terms/stokes_drag.h"
#include "core/terms/van_der_waals.h"

namespace magfilt::terms {

// per-particle forces (paper eq. 2-4): force(model, state, i)
using BodyTerms = std::tuple<GravityBuoyancy, StokesDrag, MagneticExternal>;

// pair forces on the near list, in evaluation order (the tangential term reads the
// normal term's kinematics): add<kRot>(ctx, pair, out)
using PairTerms =
    std::tuple<ContactNormal, ContactTangential, DoubleLayer, VanDerWaals, MagneticDipole>;

// calls f.template operator()<T>() for every T of the tuple, in order
template <class Tuple, class F>
constexpr void for_each_term(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<std::tuple_element_t<I, Tuple>>(), ...);
  }
  (std::make_index_sequence<std::tuple_size_v<Tuple>>{});
}

// bit I set when term I of the tuple is active in the model
template <class Tuple>
unsigned active_mask(const Model& m) {
  unsigned mask = 0, bit = 1;
  for_each_term<Tuple>([&]<class T>() {
    if (T::active(m)) mask |= bit;
    bit <<= 1;
  });
  return mask;
}

// the tuple of the terms of Tuple selected by Mask
template <class Tuple, unsigned Mask,
          class Seq = std::make_index_sequence<std::tuple_size_v<Tuple>>>
struct Subset;
template <class Tuple, unsigned Mask, std::size_t... I>
struct Subset<Tuple, Mask, std::index_sequence<I...>> {
  using type = decltype(std::tuple_cat(
      std::conditional_t<((Mask >> I) & 1u) != 0, std::tuple<std::tuple_element_t<I, Tuple>>,
                         std::tuple<>>{}...));
};

// terms whose active() is always true (static constexpr bool kAlways) are in every
// instantiation; the others each double the table.
template <class T>
constexpr bool always_on() {
  if constexpr (requires { T::kAlways; }) return T::kAlways;
  return false;
}
template <class Tuple>
constexpr unsigned always_mask() {
  unsigned mask = 0, bit = 1;
  for_each_term<Tuple>([&]<class T>() {
    if (always_on<T>()) mask |= bit;
    bit <<= 1;
  });
  return mask;
}
// spreads the bits of `compact` over the set bits of `slots` (and back)
constexpr unsigned deposit(unsigned compact, unsigned slots) {
  unsigned out = 0, src = 1;
  for (unsigned bit = 1; bit != 0; bit <<= 1)
    if (slots & bit) {
      if (compact & src) out |= bit;
      src <<= 1;
    }
  return out;
}
constexpr unsigned extract(unsigned mask, unsigned slots) {
  unsigned out = 0, dst = 1;
  for (unsigned bit = 1; bit != 0; bit <<= 1)
    if (slots & bit) {
      if (mask & bit) out |= dst;
      dst <<= 1;
    }
  return out;
}

// a table of instantiations Fn::template get<Subset, Extra>(), one per set of optional
// terms and value of kExtraBits further switches: the runtime mask picks the loop that
// holds exactly the active terms.
template <class Tuple, int kExtraBits, class Fn>
struct Dispatch {
  static constexpr unsigned kAll = (1u << std::tuple_size_v<Tuple>)-1;
  static constexpr unsigned kAlways = always_mask<Tuple>();
  static constexpr unsigned kFree = kAll & ~kAlways;
  static constexpr int kFreeBits = __builtin_popcount(kFree);
  using Ptr = decltype(Fn::template get<std::tuple<>, 0>());
  template <std::size_t... B>
  static constexpr std::array<Ptr, sizeof...(B)> make(std::index_sequence<B...>) {
    return {Fn::template get<
        typename Subset<Tuple, kAlways | deposit(B & ((1u << kFreeBits) - 1), kFree)>::type,
        (B >> kFreeBits)>()...};
  }
  static constexpr auto kTable =
      make(std::make_index_sequence<(std::size_t{1} << (kFreeBits + kExtraBits))>{});
  static Ptr pick(unsigned mask, unsigned extra) {
    return kTable[extract(mask, kFree) | (extra << kFreeBits)];
  }
};

}  // namespace magfilt::terms
