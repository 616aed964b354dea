// scene_spec.h: the (spec) options of the scene fields (proto/magfilt/v1/field_options.proto),
// read by reflection: unit, allowed range and default of every number of a scene. Validation,
// compile's defaults, --explain and docs/scenes.md all read them from here.
#pragma once

#include <string>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include "magfilt/v1/field_options.pb.h"
#include "magfilt/v1/scene.pb.h"

namespace magfilt::spec {

// the field's spec; nullptr for a field without one.
const v1::FieldSpec* of(const google::protobuf::FieldDescriptor& f);

// the field `name` of `d`; throws std::logic_error when there is none (a typo in the code).
const google::protobuf::FieldDescriptor& field(const google::protobuf::Descriptor& d,
                                               const std::string& name);

// a numeric scalar field's value as a double (integers and enums converted).
double value(const google::protobuf::Message& msg, const google::protobuf::FieldDescriptor& f);

// the value of msg.name, or its spec's default_value when it is 0. Throws std::logic_error
// for a field without a default_value.
double or_default(const google::protobuf::Message& msg, const std::string& name);

// the value at a scene path such as "domain.lx_m" (singular fields only).
double value_at(const v1::Scene& scene, const std::string& path);

// 0 is accepted and means a default (a default_value or a default_text).
bool zero_is_default(const v1::FieldSpec& s);

// the allowed range as text, e.g. "(0, 0.1]", "[0, domain.lx_m)", "[1, 200]"; the range_text
// where the range depends on other fields; "" when the field has no range.
std::string range_text(const v1::FieldSpec& s);

// the default as text, e.g. "9.81", "sqrt(2) = 1.41421", "derived"; "" without one.
std::string default_text(const v1::FieldSpec& s);

// the scene's fields left at 0 that stand for a default, one "path = default unit" a line
// (--explain prints them).
std::string defaults_used(const v1::Scene& scene);

}  // namespace magfilt::spec
