#pragma once
// What a run's data occupy, for summary.json: bytes per particle and per gas cell.
//
// Two measures, because neither alone answers "what does one more particle cost":
//   - the heap in use (glibc's mallinfo2: bytes handed out by malloc and not freed, in the
//     arenas and in mmapped blocks), as an increase over its value before the scene was set
//     up, sampled by the run loop at every monitor row and at the end and kept at its
//     largest. It counts every allocation of the run (PETSc's Vecs, Mats and DMs, hypre's
//     hierarchy, our std::vectors), but not the libraries' code, MPI's shared segments or
//     the transient buffers of an output write;
//   - the bytes the particle data hold (ParticleStore, the working set, ghosts, neighbour
//     list, history; each module adds its own), counted from the containers' capacities.
// The gas's share is the heap increase less the particles', so "per cell" includes the
// coupling's cell fields, the solvers' work vectors and the pressure preconditioner.
// The peak resident set of the process (getrusage) is reported too, for comparison with
// /usr/bin/time; it includes the libraries (~100 MB here) and is not divided.
#include <petscsys.h>

#include <cstddef>
#include <vector>

namespace tsunagi {

class JsonObject;

// Bytes of the heap in use now (0 where the C library cannot say).
std::size_t heapBytesInUse();
// Peak resident set of this process so far, bytes.
std::size_t residentPeakBytes();

template <class T, class A> std::size_t bytesOf(const std::vector<T, A> &v) { return v.capacity() * sizeof(T); }
template <class T> std::size_t bytesOf(const std::vector<std::vector<T>> &v) {
  std::size_t bytes = v.capacity() * sizeof(std::vector<T>);
  for (const std::vector<T> &inner : v) bytes += bytesOf(inner);
  return bytes;
}

// v.resize(size), but when a vector that already holds memory outgrows it, to an eighth
// more than `size` instead of std::vector's doubling: arrays sized anew at every list build
// (ghosts, pairs), which a few more entries would otherwise leave twice as large as needed.
template <class V> void resizeWithSlack(V &v, std::size_t size) {
  if (size > v.capacity() && v.capacity() > 0) v.reserve(size + size / 8);
  v.resize(size);
}

// What a scene holds on this rank when the run loop samples it (Simulation::memoryUse).
struct MemoryUse {
  std::size_t particle_bytes = 0; // the particle data's containers (see above)
  PetscInt particles = 0;         // owned particles
  PetscInt cells = 0;             // owned gas cells (0: no gas)
};

// The largest heap increase of this rank over the run, with the scene's use at that moment.
class MemoryMeter {
public:
  // Takes the baseline: call before the scene is set up.
  MemoryMeter();
  void sample(const MemoryUse &use);
  // Collective: sums over the ranks into summary["memory"].
  PetscErrorCode report(MPI_Comm comm, JsonObject *summary) const;

private:
  std::size_t baseline_ = 0, peak_ = 0;
  MemoryUse at_peak_;
  bool sampled_ = false;
};

} // namespace tsunagi
