<?xml version="1.0" encoding="UTF-8" ?>
<!-- 2-D Taylor-Green vortex: L = 1 m square of fluid, periodic in x and z, no walls, no gravity,
     laminar viscosity nu = 0.01 m^2/s (Re = U L / nu = 100 with U = 1 m/s), cs0 = 10 U (Mach 0.1).
     Particles on the nodes k*Dp, k = 0..1/Dp - 1 (pointref 0, box to 1 - Dp), so the periodic
     length is 1 m at any gencase -dp.  GenCase cannot draw the initial velocity field: the test
     writes it into Case.bi4, phase-shifted so that no particle lies on a separatrix
     (tests/test_validation_periodic.py).
     Wendland with h = 2 sqrt(2) dp (coefh 2), shifting (Shifting 3 = full, ShiftCoef -2, the
     DualSPHysics default) and density diffusion (DensityDT 2, 0.1): with h = sqrt(2) dp (coefh 1)
     or without shifting the strained particle lattice breaks up near t = 0.2-0.4 s and the kinetic
     energy ends 16-86 % below the analytic decay at 1 s. -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="0" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <rhopgradient value="1" />
            <hswl value="0" auto="true" units_comment="m" />
            <gamma value="7" />
            <speedsystem value="1" auto="false" units_comment="m/s" />
            <coefsound value="10" />
            <speedsound value="0" auto="true" units_comment="m/s" />
            <coefh value="2.0" comment="h = coefh*sqrt(2)*dp in 2-D" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.025" units_comment="m">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.1" y="0" z="-0.1" />
                <pointmax x="1.1" y="0" z="1.1" />
            </definition>
            <commands>
                <mainlist>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-0.1" z="0" />
                        <size x="#1-Dp" y="0.2" z="#1-Dp" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="Symplectic" />
            <parameter key="Kernel" value="2" comment="Wendland" />
            <parameter key="ViscoTreatment" value="3" comment="laminar" />
            <parameter key="Visco" value="0.01" units_comment="m^2/s" />
            <parameter key="DensityDT" value="2" comment="Fourtakas (no walls: same as Molteni)" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="Shifting" value="3" comment="full" />
            <parameter key="ShiftCoef" value="-2" />
            <parameter key="ShiftTFS" value="0" comment="no free surface" />
            <parameter key="XPeriodicIncY" value="0" />
            <parameter key="XPeriodicIncZ" value="0" />
            <parameter key="ZPeriodicIncX" value="0" />
            <parameter key="ZPeriodicIncY" value="0" />
            <parameter key="TimeMax" value="1.0" units_comment="s" />
            <parameter key="TimeOut" value="0.1" units_comment="s" />
        </parameters>
    </execution>
</case>
