// STREAM-like triad a = b + s c over arrays far larger than cache: the memory
// bandwidth that bounds the engine. Prints GB/s for the given thread count.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 1;
  const std::size_t n = std::size_t(1) << 25;  // 3 arrays x 256 MiB
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  double best = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  // 2 reads + 1 write (+1 write-allocate read not counted, as STREAM)
  std::printf("triad threads=%d GB_per_s=%.1f check=%.1f\n", threads, 3.0 * 8.0 * double(n) / best / 1e9, a[n / 2]);
  return 0;
}
