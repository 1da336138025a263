// The arrays that C++ does not keep in one block and that are therefore copied.
#include "python/bindings.hpp"

namespace aerobpm::python {

py::array_t<std::uint32_t> pairs_array(const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second) {
  py::array_t<std::uint32_t> out({py::ssize_t(first.size()), py::ssize_t(2)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < first.size(); ++k) w(k, 0) = first[k], w(k, 1) = second[k];
  return out;
}

}  // namespace aerobpm::python
