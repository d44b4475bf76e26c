#pragma once
// field.h5: what the field stage hands on (schemas/field.json).
#include <filesystem>

#include "field_result.h"
#include "h5file.h"

namespace isolayer::field {

void write_field(const std::filesystem::path& path, const FieldResult& field, const std::string& input_name,
                 const h5::Provenance& provenance);

// Reads and validates field.h5 (schema and checksums). The remesh report and notes are not
// read back; everything a later stage computes with is.
// @throw InputError naming the file and the problem: missing, not HDF5, another artefact, a
//        dataset missing, misshapen or failing its checksum, an unknown field method
FieldResult read_field(const std::filesystem::path& path);

}  // namespace isolayer::field
