// csv.cc: CSV header and rows from a record message's descriptor.
#include "io/csv.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace magfilt::io {
namespace pb = google::protobuf;

void check_record_field(const pb::FieldDescriptor& f) {
  if (f.is_repeated() || (f.cpp_type() != pb::FieldDescriptor::CPPTYPE_INT64 &&
                          f.cpp_type() != pb::FieldDescriptor::CPPTYPE_INT32 &&
                          f.cpp_type() != pb::FieldDescriptor::CPPTYPE_DOUBLE)) {
    throw std::invalid_argument("record column " + f.full_name() +
                                " is not an integer or double scalar column");
  }
}

std::string shortest_double(double v) {
  // the fewest significant digits (6 to 17) of "%.*g" that read back as v. the shortest
  // round-trip digit string (std::to_chars) has P digits: no precision below P can read
  // back, so the search starts at max(6, P) and almost always ends there (one format and
  // one parse per value instead of up to twelve of each).
  char buf[40];
  int prec = 6;
  if (std::isfinite(v)) {
    char digits[40];
    const auto r = std::to_chars(digits, digits + sizeof digits, v, std::chars_format::scientific);
    int p = 0;
    for (const char* c = digits; c < r.ptr && *c != 'e'; ++c) p += *c >= '0' && *c <= '9';
    prec = std::clamp(p, 6, 17);
  }
  for (; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string csv_header(const pb::Descriptor& record) {
  std::string h;
  for (int i = 0; i < record.field_count(); ++i) {
    check_record_field(*record.field(i));
    h += (i ? "," : "") + record.field(i)->name();
  }
  return h + "\n";
}

std::string csv_row(const pb::Message& record) {
  const pb::Descriptor& d = *record.GetDescriptor();
  const pb::Reflection& r = *record.GetReflection();
  std::string row;
  for (int i = 0; i < d.field_count(); ++i) {
    const pb::FieldDescriptor& f = *d.field(i);
    check_record_field(f);
    if (i) row += ',';
    switch (f.cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_INT64:
        row += std::to_string(r.GetInt64(record, &f));
        break;
      case pb::FieldDescriptor::CPPTYPE_INT32:
        row += std::to_string(r.GetInt32(record, &f));
        break;
      default:
        row += shortest_double(r.GetDouble(record, &f));
        break;
    }
  }
  return row + "\n";
}

bool csv_parse_row(std::string_view line, pb::Message* record) {
  const pb::Descriptor& d = *record->GetDescriptor();
  const pb::Reflection& r = *record->GetReflection();
  size_t pos = 0;
  for (int i = 0; i < d.field_count(); ++i) {
    const pb::FieldDescriptor& f = *d.field(i);
    check_record_field(f);
    size_t end = line.find(',', pos);
    bool last = i + 1 == d.field_count();
    if (last ? end != std::string_view::npos : end == std::string_view::npos) return false;
    if (last) end = line.size();
    std::string cell(line.substr(pos, end - pos));
    if (cell.empty()) return false;
    char* stop = nullptr;
    errno = 0;
    if (f.cpp_type() == pb::FieldDescriptor::CPPTYPE_DOUBLE) {
      double v = std::strtod(cell.c_str(), &stop);
      if (*stop) return false;
      r.SetDouble(record, &f, v);
    } else {
      long long v = std::strtoll(cell.c_str(), &stop, 10);
      if (*stop || errno == ERANGE) return false;
      if (f.cpp_type() == pb::FieldDescriptor::CPPTYPE_INT64) {
        r.SetInt64(record, &f, int64_t(v));
      } else {
        r.SetInt32(record, &f, int32_t(v));
      }
    }
    pos = end + 1;
  }
  return true;
}

}  // namespace magfilt::io
