<?xml version="1.0" encoding="UTF-8" ?>
<!-- Start-up plane Poiseuille flow (Morris, Fox & Zhu 1997): plates at z = 0 and z = L = 1e-3 m,
     periodic in x (channel 10 dp long), laminar viscosity nu = 1e-6 m^2/s, body force F = 2e-4 m/s^2
     given as gravity along x.
     The plates are drawn the way a DualSPHysics tank is drawn: the first DBC layer lies ON each wall
     (z = 0 and z = L, lattice anchored at z = 0 by pointref) with two more layers outside, and the
     fluid fills the nodes between them (L/dp - 1 rows).  DBC boundary particles are zero-velocity
     points, so the no-slip wall sits at the boundary particles (Crespo et al. 2007); putting the
     first layer dp/2 outside the walls instead gives a channel wider by about 1.3 dp
     (tests/test_validation_periodic.py).  All positions are in Dp so that gencase -dp refines it.
     cs0 = 0.05 m/s fixed (2000 u_max, Mach 5e-4): dt = 0.2 h/cs0 stays below the viscous limit
     0.125 h^2/nu down to dp = 2.5e-5. -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="2e-4" y="0" z="0" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <rhopgradient value="1" />
            <hswl value="0" auto="true" units_comment="m" />
            <gamma value="7" />
            <speedsystem value="0.005" auto="false" units_comment="m/s" />
            <coefsound value="10" />
            <speedsound value="0" auto="true" units_comment="m/s" />
            <coefh value="1.0" comment="h = coefh*sqrt(2)*dp in 2-D" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="5e-5" units_comment="m">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-1e-4" y="0" z="-2e-4" />
                <pointmax x="6e-4" y="0" z="1.2e-3" />
            </definition>
            <commands>
                <mainlist>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-1e-4" z="0" />
                        <size x="#9.2*Dp" y="2e-4" z="1e-3" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-1e-4" z="#-2*Dp" />
                        <size x="#9.2*Dp" y="2e-4" z="#2*Dp" />
                    </drawbox>
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-1e-4" z="1e-3" />
                        <size x="#9.2*Dp" y="2e-4" z="#2*Dp" />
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
            <parameter key="Visco" value="1e-6" units_comment="m^2/s" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" comment="Fourtakas (cancelled next to the DBC walls)" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="Shifting" value="3" comment="full: the numerics of the Taylor-Green case, so the two share one compiled variant" />
            <parameter key="ShiftCoef" value="-2" />
            <parameter key="ShiftTFS" value="0" comment="no free surface" />
            <parameter key="XPeriodicIncY" value="0" />
            <parameter key="XPeriodicIncZ" value="0" />
            <parameter key="TimeMax" value="1.0" units_comment="s" />
            <parameter key="TimeOut" value="0.0225" units_comment="s" />
        </parameters>
    </execution>
</case>
