/* What the two C masters share (tests/windows/master.c for FMI 2.0, tests/fmi3/master.c for FMI
 * 3.0): loading the library on Linux (dlopen) or Windows (LoadLibrary), the script's numbers as
 * hexadecimal bit patterns (no C library's decimal conversion can differ between the builds), the
 * value-reference lists, the outputs printed as bits, and the serialized state's file. Each master
 * keeps only its version's calls. */
#ifndef MASTER_H
#define MASTER_H

#include <inttypes.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _WIN32
#include <fcntl.h>
#include <io.h>
#include <windows.h>
#else
#include <dlfcn.h>
#endif

#define MAX_VARIABLES 64
#define MAX_LINE 4096
#define MAX_STATE (1 << 20)

static void fail(const char *what) {
    fprintf(stderr, "master: %s\n", what);
    exit(1);
}

#ifdef _WIN32
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static void *symbol(void *library, const char *name) { return (void *)GetProcAddress((HMODULE)library, name); }
#else
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(void *library, const char *name) { return dlsym(library, name); }
#endif

static void *library;

/* The library of argv[1] and the script of argv[2], opened; stdout in binary mode, so that both
 * builds print "\n", not "\r\n", and their outputs are equal bytes. */
static FILE *open_master(int argc, char **argv) {
    if (argc != 3) fail("usage: master LIBRARY SCRIPT");
#ifdef _WIN32
    _setmode(_fileno(stdout), _O_BINARY);
#endif
    library = open_library(argv[1]);
    if (!library) fail("cannot load the library");
    FILE *script = fopen(argv[2], "r");
    if (!script) fail("cannot open the script");
    return script;
}

static void *function(const char *name) {
    void *f = symbol(library, name);
    if (!f) {
        fprintf(stderr, "master: the library does not export %s\n", name);
        exit(1);
    }
    return f;
}

/* Anything but OK (0) or Warning (1), the same codes in both versions, ends the run. */
static void check(int status, const char *call) {
    if (status > 1) {
        fprintf(stderr, "master: %s returned status %d\n", call, status);
        exit(1);
    }
}

static double real_of(const char *bits) {
    uint64_t u = strtoull(bits, NULL, 16);
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

static void print_bits(double value, bool first) {
    uint64_t u;
    memcpy(&u, &value, sizeof u);
    printf(first ? "%016" PRIx64 : " %016" PRIx64, u);
}

/* Reads N value references from the rest of the line into vrs. */
static size_t read_references(char *rest, uint32_t *vrs) {
    size_t n = strtoul(strtok(rest, " \n"), NULL, 10);
    if (n > MAX_VARIABLES) fail("too many variables");
    for (size_t i = 0; i < n; i++) {
        char *token = strtok(NULL, " \n");
        if (!token) fail("fewer value references than announced");
        vrs[i] = (uint32_t)strtoul(token, NULL, 10);
    }
    return n;
}

/* A step's input values, after its time and step size, from the rest of the step's line. */
static void read_inputs(size_t n, double *values) {
    for (size_t i = 0; i < n; i++) {
        char *token = strtok(NULL, " \n");
        if (!token) fail("fewer input values than inputs");
        values[i] = real_of(token);
    }
}

static void write_state(const char *path, const void *bytes, size_t size) {
    FILE *out = fopen(path, "wb");
    if (!out || fwrite(bytes, 1, size, out) != size || fclose(out)) fail("cannot write the state file");
}

/* The state file's bytes, in a buffer the caller frees; their number in *size. */
static void *read_state(const char *path, size_t *size) {
    FILE *in = fopen(path, "rb");
    if (!in) fail("cannot open the state file");
    void *bytes = malloc(MAX_STATE);
    if (!bytes) fail("out of memory");
    *size = fread(bytes, 1, MAX_STATE, in);
    fclose(in);
    return bytes;
}

#endif
