"""The shared library exports every FMI 2.0 Co-Simulation function (importers look them all up, and
some refuse an FMU that lacks one), under its plain name."""

import ctypes
import os

FMI2_CO_SIMULATION_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative
fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep fmi2GetStatus
fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus
""".split()


def test_all_34_functions_are_exported(unzipdir):
    assert len(FMI2_CO_SIMULATION_FUNCTIONS) == 34
    library = ctypes.CDLL(os.path.join(unzipdir, "binaries", "linux64", "HalfVehicleRoll.so"))
    missing = [name for name in FMI2_CO_SIMULATION_FUNCTIONS if not hasattr(library, name)]
    assert not missing
    library.fmi2GetVersion.restype = ctypes.c_char_p
    library.fmi2GetTypesPlatform.restype = ctypes.c_char_p
    assert library.fmi2GetVersion() == b"2.0"
    assert library.fmi2GetTypesPlatform() == b"default"
