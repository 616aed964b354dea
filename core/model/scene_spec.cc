// scene_spec.cc: reading the (spec) field options by reflection.
#include "core/model/scene_spec.h"

#include "core/format.h"

#include <stdexcept>

namespace magfilt::spec {
namespace pb = google::protobuf;

const v1::FieldSpec* of(const pb::FieldDescriptor& f) {
  if (!f.options().HasExtension(v1::spec)) return nullptr;
  return &f.options().GetExtension(v1::spec);
}

const pb::FieldDescriptor& field(const pb::Descriptor& d, const std::string& name) {
  const pb::FieldDescriptor* f = d.FindFieldByName(name);
  if (!f) throw std::logic_error(d.full_name() + " has no field " + name);
  return *f;
}

double value(const pb::Message& msg, const pb::FieldDescriptor& f) {
  const pb::Reflection& r = *msg.GetReflection();
  switch (f.cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
      return r.GetDouble(msg, &f);
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return r.GetFloat(msg, &f);
    case pb::FieldDescriptor::CPPTYPE_INT32:
      return r.GetInt32(msg, &f);
    case pb::FieldDescriptor::CPPTYPE_INT64:
      return static_cast<double>(r.GetInt64(msg, &f));
    case pb::FieldDescriptor::CPPTYPE_UINT32:
      return r.GetUInt32(msg, &f);
    case pb::FieldDescriptor::CPPTYPE_UINT64:
      return static_cast<double>(r.GetUInt64(msg, &f));
    case pb::FieldDescriptor::CPPTYPE_ENUM:
      return r.GetEnumValue(msg, &f);
    case pb::FieldDescriptor::CPPTYPE_BOOL:
      return r.GetBool(msg, &f) ? 1 : 0;
    default:
      throw std::logic_error(f.full_name() + " is not a number");
  }
}

double or_default(const pb::Message& msg, const std::string& name) {
  const pb::FieldDescriptor& f = field(*msg.GetDescriptor(), name);
  const v1::FieldSpec* s = of(f);
  if (!s || !s->has_default_value())
    throw std::logic_error(f.full_name() + " has no default_value");
  const double v = value(msg, f);
  return v != 0 ? v : s->default_value();
}

double value_at(const v1::Scene& scene, const std::string& path) {
  const pb::Message* msg = &scene;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string name = path.substr(start, dot == std::string::npos ? dot : dot - start);
    const pb::FieldDescriptor& f = field(*msg->GetDescriptor(), name);
    if (dot == std::string::npos) return value(*msg, f);
    msg = &msg->GetReflection()->GetMessage(*msg, &f);
    start = dot + 1;
  }
}

bool zero_is_default(const v1::FieldSpec& s) {
  return s.has_default_value() || !s.default_text().empty();
}

std::string range_text(const v1::FieldSpec& s) {
  if (!s.range_text().empty()) return s.range_text();
  const bool has_max = s.has_max() || !s.max_field().empty();
  if (!s.has_min() && !has_max) return "";
  const std::string hi = !s.max_field().empty() ? s.max_field()
                         : s.has_max()          ? sig(s.max())
                                                : "inf";
  return std::string(s.has_min() && !s.min_exclusive() ? "[" : "(") +
         (s.has_min() ? sig(s.min()) : "-inf") + ", " + hi +
         (has_max && !s.max_exclusive() ? "]" : ")");
}

std::string default_text(const v1::FieldSpec& s) {
  if (s.has_default_value() && !s.default_text().empty())
    return s.default_text() + " = " + sig(s.default_value());
  if (s.has_default_value()) return sig(s.default_value());
  return s.default_text();
}

namespace {

void defaults_of(const pb::Message& msg, const std::string& prefix, std::string& out) {
  const pb::Descriptor& d = *msg.GetDescriptor();
  for (int i = 0; i < d.field_count(); ++i) {
    const pb::FieldDescriptor& f = *d.field(i);
    if (f.is_repeated()) continue;
    const std::string path = prefix.empty() ? f.name() : prefix + "." + f.name();
    if (f.cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      defaults_of(msg.GetReflection()->GetMessage(msg, &f), path, out);
      continue;
    }
    const v1::FieldSpec* s = of(f);
    if (!s || !zero_is_default(*s) || value(msg, f) != 0) continue;
    const bool unit = s->has_default_value() && s->unit() != "-";
    out += "  " + path + " = " + default_text(*s) + (unit ? " " + s->unit() : "") + "\n";
  }
}

}  // namespace

std::string defaults_used(const v1::Scene& scene) {
  std::string out;
  defaults_of(scene, "", out);
  return out;
}

}  // namespace magfilt::spec
