# Closed loop BrakeHydraulics <-> SealDrag in fmpy, 1 s: the pedal is pushed to 20 mm at
# 50 mm/s, held, released at 50 mm/s from t = 0.4 s, and left at rest. The pedal travel is computed once per communication
# step and held over it (the FMUs do not interpolate inputs).
# Run it in the folder that holds SealDrag.fmu and BrakeHydraulics.fmu.
# Coupling: Gauss-Seidel, hydraulics first; the seal force reaches the hydraulics one step late.
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def load(path, name):
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), instanceName=name,
                    modelIdentifier=md.coSimulation.modelIdentifier)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


hyd, H = load('BrakeHydraulics.fmu', 'hydraulics')
seal, S = load('SealDrag.fmu', 'seal')
h = 1e-4                      # communication step [s]
force = 0.0                   # seal.friction_force of the last step [N]
extended = 0.0                # largest piston displacement [m]
for k in range(10000):
    t = k * h
    pedal = max(0.0, min(0.05 * t, 0.020, 0.05 * (0.8 - t)))    # pedal travel [m]
    hyd.setReal([H['pedal_travel'], H['seal_force']], [pedal, force])
    hyd.doStep(t, h)
    v, p, x = hyd.getReal([H['piston_velocity'], H['caliper_pressure'],
                           H['piston_displacement']])
    seal.setReal([S['piston_velocity'], S['seal_pressure']], [v, p])
    seal.doStep(t, h)
    force, = seal.getReal([S['friction_force']])
    extended = max(extended, x)

drag, = hyd.getReal([H['drag_torque']])
# Prints how far the piston came out, how far the seal pulled it back after the release, what
# is left, and the residual drag torque of the pads that still touch the disc.
print(f'extension {extended * 1e3:.4f} mm, came back {(extended - x) * 1e3:.4f} mm, '
      f'left {x * 1e3:.4f} mm, drag torque {drag:.3f} N.m')
for fmu in (seal, hyd):
    fmu.terminate()
    fmu.freeInstance()
