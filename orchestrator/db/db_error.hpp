#pragma once
#include <stdexcept>
#include <string>

namespace jamlab::orch {

class DbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace jamlab::orch
