#pragma once
// Bitwise comparison of two structs field by field, through their declarations (a default written twice, or a
// value copied by hand, differs in its last bit as much as in its first), and of two models part by part.
#include <catch2/catch.hpp>

#include <cstring>
#include <type_traits>
#include <variant>

#include "experiments/model.hpp"
#include "kernel/params.hpp"

namespace aerobpm::testing {

template <class T>
void check_same_bits(Fields<T> fields, const T& a, const T& b) {
  for (const Field<T>& field : fields)
    std::visit([&](auto member) {
      INFO(field.spec.key);
      CHECK(std::memcmp(&(a.*member), &(b.*member), sizeof(a.*member)) == 0);
    }, field.member);
}

// What a model file carries (ModelMaterial): its numbers, the bond law and its coefficients, the contact law.
inline void check_same_material(const ModelSpec& a, const ModelSpec& b) {
  check_same_bits(model_material_params(), a, b);
  REQUIRE(a.bond_law.index() == b.bond_law.index());
  std::visit([&](const auto& law) {
    using Law = std::decay_t<decltype(law)>;
    check_same_bits(Fields<Law>(Law::fields), law, std::get<Law>(b.bond_law));
  }, a.bond_law);
  check_same_bits(Fields<ContactLaw>(ContactLaw::fields), a.contact, b.contact);
  CHECK(std::memcmp(&a.contact.damping, &b.contact.damping, sizeof(double)) == 0);
}

// The rest of a model: the settings of the scene it runs in.
inline void check_same_scene(const ModelSpec& a, const ModelSpec& b) {
  check_same_bits(model_scene_params(), a, b);
  check_same_bits(Fields<Effects>(Effects::fields), a.effects, b.effects);
  check_same_bits(Fields<SolverSettings>(SolverSettings::fields), a.solver, b.solver);
}

}  // namespace aerobpm::testing
