// csv.h: CSV header and rows of any flat record message, columns taken from the message's
// descriptor (field order = column order, column name = proto field name). samples.csv and
// particles.csv are written this way by magfilt-sim and by `magfilt samples|particles --csv`,
// so both give the same columns and bytes.
#pragma once

#include <string>
#include <string_view>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include "magfilt/v1/job.pb.h"

namespace magfilt::io {

// "a,b,c\n" from the field names. Throws std::invalid_argument for a field that is not an
// integer or double scalar (records are flat).
std::string csv_header(const google::protobuf::Descriptor& record);
// one row: integers in decimal, doubles in their shortest round-trip text.
std::string csv_row(const google::protobuf::Message& record);

// one row of csv_row's output (without the newline) back into `record`, fields in
// descriptor order. False (record partly set) on a wrong column count or a cell that is
// not a number of the field's type; doubles read back exactly what csv_row wrote.
bool csv_parse_row(std::string_view line, google::protobuf::Message* record);

// a record column is an int32, int64 or double scalar; throws std::invalid_argument naming
// any other field (records are flat).
void check_record_field(const google::protobuf::FieldDescriptor& f);

// shortest text that parses back to exactly v (%.17g trimmed to the fewest digits).
std::string shortest_double(double v);

// samples.csv: the Sample fields (seq first).
inline std::string samples_csv_header() { return csv_header(*v1::Sample::descriptor()); }
inline std::string samples_csv_row(const v1::Sample& s) { return csv_row(s); }
// particles.csv: the Particle fields (id, diameter_m, x_m, ..., vz_m_per_s).
inline std::string particles_csv_header() { return csv_header(*v1::Particle::descriptor()); }
inline std::string particles_csv_row(const v1::Particle& p) { return csv_row(p); }

}  // namespace magfilt::io
