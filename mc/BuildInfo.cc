#include <Eigen/Core>
#include <gsl/gsl_version.h>
#include <hdf5.h>
#include <metis.h>
#include <mpi.h>
#include <sstream>
#include <string>

#include "BuildInfo.h"
#include "Verbs.h"

namespace sgf::cli {

std::string versionText() {
  std::ostringstream os;
  os << "sgf-mc " << SGF_VERSION << " (git " << SGF_GIT_REVISION << ")\n";
  char mpi[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(mpi, &len);
  std::string mpiText(mpi, static_cast<std::size_t>(len));
  if (const auto cut = mpiText.find_first_of(",\n"); cut != std::string::npos) mpiText.resize(cut);
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  os << "  MPI    " << mpiText << " (MPI " << MPI_VERSION << "." << MPI_SUBVERSION << ")\n";
  os << "  HDF5   " << maj << "." << min << "." << rel << " (parallel)\n";
  os << "  Eigen  " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION << "\n";
  os << "  GSL    " << gsl_version << "\n";
  os << "  METIS  " << METIS_VER_MAJOR << "." << METIS_VER_MINOR << "." << METIS_VER_SUBMINOR;
  return os.str();
}

}  // namespace sgf::cli
