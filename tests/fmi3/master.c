/* A minimal FMI 3.0 Co-Simulation master, one source for Linux (dlopen) and Windows (LoadLibrary),
 * so that tests/aarch64.rs and tests/windows.rs can run the same script through the FMI 3.0
 * binaries of one FMU (x86_64-linux, aarch64-linux under qemu, x86_64-windows under wine) and
 * compare the outputs bit for bit. Its scripts are those of the FMI 2.0 master
 * (tests/windows/master.c; tests/common/masters.rs writes them), less `integer`; each step's line also
 * gives lastSuccessfulTime.
 *
 * usage: master LIBRARY SCRIPT
 *
 * The script has one command per line; every Float64 is the hexadecimal bit pattern of an IEEE
 * double, so that no C library's decimal conversion can differ between the builds:
 *   instantiate TOKEN         fmi3InstantiateCoSimulation (no event mode, no early return)
 *   initialize                fmi3EnterInitializationMode(startTime 0, no tolerance, no stop time),
 *                             fmi3ExitInitializationMode
 *   inputs N VR...            the value references that each `step` sets, in order
 *   outputs N VR...           the value references printed after each `step`, in order
 *   step T H BITS...          set the inputs, fmi3DoStep(T, H), print lastSuccessfulTime and the
 *                             outputs in hex
 *   save FILE                 fmi3GetFMUState, fmi3SerializeFMUState into FILE, fmi3FreeFMUState
 *   restore FILE              fmi3DeserializeFMUState from FILE, fmi3SetFMUState, fmi3FreeFMUState
 * Anything but fmi3OK or fmi3Warning (the linear tyre's negative-load warning on the double bump,
 * logged on stderr like every message), and a step that asks for event handling, returns early or
 * asks to terminate (none of which this master allowed), ends the run with exit status 1 and a
 * message on stderr. */
#include "../common/master.h"

/* The FMI 3.0 C types this master needs (fmi3PlatformTypes.h, fmi3FunctionTypes.h). */
typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef double fmi3Float64;
typedef bool fmi3Boolean;
typedef const char *fmi3String;
typedef uint8_t fmi3Byte;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);
typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment, fmi3Float64, fmi3Boolean, fmi3Boolean,
                                               fmi3Boolean, fmi3Boolean, fmi3Boolean *, fmi3Float64 *);

static void log_message(fmi3InstanceEnvironment environment, fmi3Status status, fmi3String category,
                        fmi3String message) {
    (void)environment;
    fprintf(stderr, "[%s] (status %d): %s\n", category, (int)status, message);
}

int main(int argc, char **argv) {
    FILE *script = open_master(argc, argv);

    typedef fmi3Instance (*Instantiate)(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                        fmi3Boolean, const fmi3ValueReference *, size_t, fmi3InstanceEnvironment,
                                        fmi3LogMessageCallback, fmi3IntermediateUpdateCallback);
    typedef fmi3Status (*EnterInitialization)(fmi3Instance, fmi3Boolean, fmi3Float64, fmi3Float64, fmi3Boolean,
                                              fmi3Float64);
    typedef fmi3Status (*Plain)(fmi3Instance);
    typedef fmi3Status (*SetFloat64)(fmi3Instance, const fmi3ValueReference *, size_t, const fmi3Float64 *, size_t);
    typedef fmi3Status (*GetFloat64)(fmi3Instance, const fmi3ValueReference *, size_t, fmi3Float64 *, size_t);
    typedef fmi3Status (*DoStep)(fmi3Instance, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Boolean *, fmi3Boolean *,
                                 fmi3Boolean *, fmi3Float64 *);
    typedef fmi3Status (*GetState)(fmi3Instance, fmi3FMUState *);
    typedef fmi3Status (*SetState)(fmi3Instance, fmi3FMUState);
    typedef fmi3Status (*FreeState)(fmi3Instance, fmi3FMUState *);
    typedef fmi3Status (*StateSize)(fmi3Instance, fmi3FMUState, size_t *);
    typedef fmi3Status (*Serialize)(fmi3Instance, fmi3FMUState, fmi3Byte *, size_t);
    typedef fmi3Status (*Deserialize)(fmi3Instance, const fmi3Byte *, size_t, fmi3FMUState *);

    fmi3Instance c = NULL;
    fmi3ValueReference inputs[MAX_VARIABLES], outputs[MAX_VARIABLES];
    size_t n_inputs = 0, n_outputs = 0;
    char line[MAX_LINE];
    while (fgets(line, sizeof line, script)) {
        char *command = strtok(line, " \n");
        char *rest = strtok(NULL, "\n");
        if (!command) continue;
        if (!strcmp(command, "instantiate")) {
            c = ((Instantiate)function("fmi3InstantiateCoSimulation"))("master", rest, NULL, false, false, false,
                                                                       false, NULL, 0, NULL, log_message, NULL);
            if (!c) fail("fmi3InstantiateCoSimulation returned NULL");
        } else if (!strcmp(command, "initialize")) {
            check(((EnterInitialization)function("fmi3EnterInitializationMode"))(c, false, 0.0, 0.0, false, 0.0),
                  "fmi3EnterInitializationMode");
            check(((Plain)function("fmi3ExitInitializationMode"))(c), "fmi3ExitInitializationMode");
        } else if (!strcmp(command, "inputs")) {
            n_inputs = read_references(rest, inputs);
        } else if (!strcmp(command, "outputs")) {
            n_outputs = read_references(rest, outputs);
        } else if (!strcmp(command, "step")) {
            fmi3Float64 t = real_of(strtok(rest, " ")), h = real_of(strtok(NULL, " \n"));
            fmi3Float64 values[MAX_VARIABLES];
            read_inputs(n_inputs, values);
            if (n_inputs)
                check(((SetFloat64)function("fmi3SetFloat64"))(c, inputs, n_inputs, values, n_inputs),
                      "fmi3SetFloat64");
            fmi3Boolean event_handling_needed = true, terminate = true, early_return = true;
            fmi3Float64 last_successful_time = -1.0;
            check(((DoStep)function("fmi3DoStep"))(c, t, h, true, &event_handling_needed, &terminate, &early_return,
                                                   &last_successful_time),
                  "fmi3DoStep");
            if (event_handling_needed) fail("fmi3DoStep asked for event handling without event mode");
            if (terminate) fail("fmi3DoStep asked to terminate the simulation");
            if (early_return) fail("fmi3DoStep returned early, which was not allowed");
            check(((GetFloat64)function("fmi3GetFloat64"))(c, outputs, n_outputs, values, n_outputs),
                  "fmi3GetFloat64");
            print_bits(last_successful_time, true);
            for (size_t i = 0; i < n_outputs; i++) print_bits(values[i], false);
            printf("\n");
        } else if (!strcmp(command, "save")) {
            fmi3FMUState state = NULL;
            size_t size = 0;
            check(((GetState)function("fmi3GetFMUState"))(c, &state), "fmi3GetFMUState");
            check(((StateSize)function("fmi3SerializedFMUStateSize"))(c, state, &size), "fmi3SerializedFMUStateSize");
            fmi3Byte *bytes = malloc(size);
            if (!bytes) fail("out of memory");
            check(((Serialize)function("fmi3SerializeFMUState"))(c, state, bytes, size), "fmi3SerializeFMUState");
            check(((FreeState)function("fmi3FreeFMUState"))(c, &state), "fmi3FreeFMUState");
            write_state(rest, bytes, size);
            free(bytes);
        } else if (!strcmp(command, "restore")) {
            size_t size = 0;
            fmi3Byte *bytes = read_state(rest, &size);
            fmi3FMUState state = NULL;
            check(((Deserialize)function("fmi3DeserializeFMUState"))(c, bytes, size, &state),
                  "fmi3DeserializeFMUState");
            check(((SetState)function("fmi3SetFMUState"))(c, state), "fmi3SetFMUState");
            check(((FreeState)function("fmi3FreeFMUState"))(c, &state), "fmi3FreeFMUState");
            free(bytes);
        } else {
            fail("unknown command in the script");
        }
    }
    fclose(script);
    if (c) {
        check(((Plain)function("fmi3Terminate"))(c), "fmi3Terminate");
        ((void (*)(fmi3Instance))function("fmi3FreeInstance"))(c);
    }
    return fflush(stdout) == 0 ? 0 : 1;
}
