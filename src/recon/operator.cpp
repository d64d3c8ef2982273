#include "recon/operator.hpp"

#include "core/error.hpp"

namespace stinr {

void LinearOperator::check(const View& v, const Shape& s, const char* what) {
  if (!v.buf || v.count != s.count())
    bad_input(name() + ": " + what + " holds " + std::to_string(v.count) + " floats, shape " + s.str() +
              " needs " + std::to_string(s.count()));
}

}  // namespace stinr
