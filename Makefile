# apmap: the two commands that matter are `make demo` and `make test` (README.md).
# Every target installs missing Debian packages first (scripts/bootstrap, idempotent).

BUILD     ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
JOBS      ?= $(shell nproc)
GENERATOR ?= Ninja
CMAKE_ARGS ?=
FUZZ_SECONDS ?= 60

.PHONY: all bootstrap configure build demo test bench asan fuzz eval format check-format tidy clean

all: build

bootstrap:
	@scripts/bootstrap

configure: bootstrap
	cmake -S . -B $(BUILD) -G $(GENERATOR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	scripts/demo $(BUILD)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build
	scripts/bench $(BUILD)

asan: bootstrap
	cmake -S . -B $(ASAN_BUILD) -G $(GENERATOR) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DAPMAP_SANITIZE=ON -DAPMAP_BUILD_BENCH=OFF $(CMAKE_ARGS)
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp \
	  ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS)

# The warning gate (-Werror) is the GCC build of `make test`; clang's -Wconversion family is
# wider (sign conversions), so the fuzz build reports those as warnings only.
fuzz: bootstrap
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G $(GENERATOR) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DAPMAP_FUZZ=ON -DAPMAP_WERROR=OFF -DAPMAP_BUILD_BENCH=OFF $(CMAKE_ARGS)
	cmake --build $(FUZZ_BUILD) -j $(JOBS)
	scripts/fuzz $(FUZZ_BUILD) $(FUZZ_SECONDS)

eval: build
	scripts/eval $(BUILD)

format:
	git ls-files '*.cc' '*.h' '*.c' | xargs clang-format -i

check-format: bootstrap
	scripts/check_format

tidy: configure
	git ls-files 'src/*.cc' 'apps/*.cc' | xargs clang-tidy -p $(BUILD) --quiet

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
