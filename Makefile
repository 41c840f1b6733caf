# greenpack: the two commands a fresh Debian machine needs are `make demo` and `make test`.
BUILD ?= build
JOBS  ?= $(shell nproc)

.PHONY: all deps build demo test bench asan clean

all: build

deps:
	@./scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	@./scripts/demo.sh $(BUILD)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# the unit tests and the hostile-input tests under AddressSanitizer and UBSan (a separate build
# in build-asan; about 15 min on 2 cores, so not part of `make test`)
asan: deps
	@cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" >/dev/null
	@cmake --build build-asan -j $(JOBS)
	@cd build-asan && export ASAN_OPTIONS=detect_leaks=0 && ctest --output-on-failure -j $(JOBS) -L unit && \
	  ctest --output-on-failure -j $(JOBS) -R "HostileTable"

bench: build
	@./bench/run_bench.sh $(BUILD)
	@./bench/run_cg_bench.sh $(BUILD)

clean:
	rm -rf $(BUILD)
