#pragma once
// Bitwise comparison of two structs field by field, through their declarations (a default written twice, or a
// value copied by hand, differs in its last bit as much as in its first).
#include <catch2/catch.hpp>

#include <cstring>
#include <variant>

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

}  // namespace aerobpm::testing
