#include "core/memory.h"

#include "core/output.h"

#include <algorithm>

#include <sys/resource.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace tsunagi {

std::size_t heapBytesInUse() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  // uordblks: bytes in use in the arenas; hblkhd: in blocks malloc mmapped on its own
  // (large arrays, above M_MMAP_THRESHOLD).
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;
#else
  return 0;
#endif
}

std::size_t residentPeakBytes() {
  struct rusage usage;
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return (std::size_t)usage.ru_maxrss * 1024; // Linux reports kB
}

MemoryMeter::MemoryMeter() : baseline_(heapBytesInUse()) {}

void MemoryMeter::sample(const MemoryUse &use) {
  const std::size_t now = heapBytesInUse();
  const std::size_t increase = now > baseline_ ? now - baseline_ : 0;
  if (!sampled_ || increase >= peak_) {
    peak_ = increase;
    at_peak_ = use;
    sampled_ = true;
  }
}

PetscErrorCode MemoryMeter::report(MPI_Comm comm, JsonObject *summary) const {
  PetscFunctionBeginUser;
  // Sums over the ranks (each rank's largest; they need not fall at the same sample).
  const std::size_t particle_bytes = std::min(at_peak_.particle_bytes, peak_);
  double mine[5] = {(double)peak_, (double)particle_bytes, (double)at_peak_.particles, (double)at_peak_.cells,
                    (double)residentPeakBytes()};
  double total[5];
  PetscCallMPI(MPI_Allreduce(mine, total, 5, MPI_DOUBLE, MPI_SUM, comm));
  const double heap = total[0], particles_bytes = total[1], particles = total[2], cells = total[3];
  JsonObject memory;
  memory.set("heap_increase_bytes", heap).set("particle_bytes", particles_bytes);
  if (particles > 0) memory.set("bytes_per_particle", particles_bytes / particles);
  if (cells > 0) {
    memory.set("gas_bytes", heap - particles_bytes).set("bytes_per_cell", (heap - particles_bytes) / cells);
  } else if (particles > 0) {
    // No gas: what the particle containers do not account for (solver tables, MPI buffers).
    memory.set("other_bytes", heap - particles_bytes);
  }
  memory.set("resident_peak_bytes", total[4]);
  memory.set("measure", heapBytesInUse() > 0 ? "glibc mallinfo2, sampled at the monitor rows" : "unavailable");
  summary->set("memory", memory);
  PetscFunctionReturn(0);
}

} // namespace tsunagi
