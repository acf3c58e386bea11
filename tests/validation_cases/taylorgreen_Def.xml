<?xml version="1.0" encoding="UTF-8" ?>
<!-- 2-D Taylor-Green vortex: L = 1 m square of fluid, periodic in x and z, no walls, no gravity,
     laminar viscosity nu = 0.01 m^2/s (Re = U L / nu = 100 with U = 1 m/s), cs0 = 10 U.  Particles
     at cell centres (pointref dp/2).  GenCase cannot draw the initial velocity field: the test
     writes it into Case.bi4 (tests/test_validation_periodic.py). -->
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
            <coefh value="1.0" comment="h = coefh*sqrt(2)*dp in 2-D" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.05" units_comment="m">
                <pointref x="0.025" y="0" z="0.025" />
                <pointmin x="-0.1" y="0" z="-0.1" />
                <pointmax x="1.1" y="0" z="1.1" />
            </definition>
            <commands>
                <mainlist>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.025" y="-0.1" z="0.025" />
                        <size x="0.95" y="0.2" z="0.95" />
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
            <parameter key="DensityDT" value="0" />
            <parameter key="Shifting" value="0" />
            <parameter key="XPeriodicIncY" value="0" />
            <parameter key="XPeriodicIncZ" value="0" />
            <parameter key="ZPeriodicIncX" value="0" />
            <parameter key="ZPeriodicIncY" value="0" />
            <parameter key="TimeMax" value="1.0" units_comment="s" />
            <parameter key="TimeOut" value="0.1" units_comment="s" />
        </parameters>
    </execution>
</case>
