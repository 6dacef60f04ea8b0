#pragma once
// What a MAT v4 file's variable headers claim, checked before libmatio reads them. libmatio treats a
// file without a level-5 header as v4 and allocates a variable's name as its header declares
// (Mat_Open already reads the first header): a 317-byte file declaring a 1.7 GB name cost 3.7 s
// and 1.6 GB (found by fuzz/mat_reader_fuzz.cc). Format: MathWorks, "MAT-File Format", Level 4.

#include <string>

namespace hydroid::data_detail {

/// Throws InputError naming `path` when a variable header of the v4 MAT file `contents` claims
/// more than the file holds: a name or data (rows x columns x element size, twice if complex)
/// longer than what follows the header, or negative dimensions. Checks the variables in order up
/// to the first header libmatio would not take as v4 (it stops there too); files with a level-5
/// or v7.3 header are left to check_mat_v5_claims and HDF5.
void check_mat_v4_claims(const std::string& path, const std::string& contents);

}  // namespace hydroid::data_detail
