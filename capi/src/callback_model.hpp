// Host models: a labecop::Model whose operations are the C callbacks of an
// lbc_model_callbacks table (labecop.h, "host models"; docs/c-api.md).
#pragma once

#include <memory>

#include "labecop/labecop.h"
#include "labecop/model.hpp"

namespace lbc_detail {

// Checks the table (throws Error(invalid) naming the field) and returns the
// factory of its instances; the table's strings and arrays are copied.
std::shared_ptr<const labecop::ModelFactory> make_callback_factory(const lbc_model_callbacks& cb,
                                                                   void* payload);

}  // namespace lbc_detail
