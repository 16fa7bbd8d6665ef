#pragma once
// A stage's parameters bound to the members of its typed struct, so that each
// key is written once -- in its ParamSpec -- and the stage gets the struct:
//
//   const ParamBindings<PolarParams>& PolarParams::bindings() {
//     static const auto b = ParamBindings<PolarParams>()
//         .add(&PolarParams::levels, ParamSpec::integer("levels", ...))
//         .use(&PolarParams::seed, SamplingParams::bindings(), &SamplingParams::seed);
//     return b;
//   }
//   ... PolarParams p = PolarParams::bindings().read(stageParams);
//
// add() describes a parameter this stage owns; use() reads one an earlier
// stage owns, named by that stage's member (a renamed key, or a member bound
// to nothing, fails when the bindings are built, at start-up, not when a user
// first moves that slider). Members may be bool, integral, floating point or
// an enum whose enumerators are in the order of the Choice's names.
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <type_traits>
#include <typeindex>
#include <vector>

#include "framework/errors.h"
#include "framework/params.h"
#include "framework/pipeline.h"

namespace orchard {

template <class P>
class ParamBindings {
 public:
  template <class M>
  ParamBindings& add(M P::*member, ParamSpec spec) {
    bindings_.push_back({spec.key, offsetOf(member), typeid(M), setter(member)});
    specs_.push_back(std::move(spec));
    return *this;
  }

  template <class M, class Q, class N>
  ParamBindings& use(M P::*member, const ParamBindings<Q>& upstream, N Q::*upstreamMember) {
    static_assert(std::is_same_v<M, N>, "a parameter is read into a member of the type it was described for");
    bindings_.push_back({upstream.keyOf(upstreamMember), offsetOf(member), typeid(M), setter(member)});
    return *this;
  }

  // The parameters this stage owns, in the order they were added.
  const ParamSpecList& specs() const { return specs_; }

  P read(const StageParams& values) const {
    P p;
    for (const Binding& b : bindings_) b.set(p, values.real(b.key));
    return p;
  }
  P read(const ParamSet& values) const {  // outside a pipeline run (tests, tools)
    P p;
    for (const Binding& b : bindings_) b.set(p, values.value(b.key));
    return p;
  }

  // The key bound to a member; orchard::Error when none is.
  template <class M>
  const std::string& keyOf(M P::*member) const {
    const std::size_t offset = offsetOf(member);
    for (const Binding& b : bindings_)
      if (b.offset == offset && b.type == std::type_index(typeid(M))) return b.key;
    throw Error("parameter bindings: a member is bound to no parameter");
  }

 private:
  struct Binding {
    std::string key;
    std::size_t offset;
    std::type_index type;
    std::function<void(P&, double)> set;
  };

  template <class M>
  static std::size_t offsetOf(M P::*member) {
    static const P probe{};
    return static_cast<std::size_t>(reinterpret_cast<const char*>(&(probe.*member)) -
                                    reinterpret_cast<const char*>(&probe));
  }

  template <class M>
  static std::function<void(P&, double)> setter(M P::*member) {
    return [member](P& p, double v) {
      if constexpr (std::is_same_v<M, bool>) p.*member = v != 0.0;
      else if constexpr (std::is_floating_point_v<M>) p.*member = static_cast<M>(v);
      else if constexpr (std::is_enum_v<M>) p.*member = static_cast<M>(static_cast<int>(std::lround(v)));
      else p.*member = static_cast<M>(std::llround(v));
    };
  }

  std::vector<Binding> bindings_;
  ParamSpecList specs_;
};

}  // namespace orchard
