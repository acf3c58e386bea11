<?xml version="1.0" encoding="UTF-8" ?>
<!-- Piston (2-D): a vertical plate (mkbound 10, 0.04 m thick) starts impulsively at t=0 with
     vx = 0.1 m/s (mvrect) and pushes a water layer 1 m long, 0.5 m deep, closed by a fixed wall
     at x = 1 m.  Speed of sound fixed at cs0 = 40 m/s (speedsystem 4 x coefsound 10), so the
     acoustic pressure jump rho0 cs0 v = 4000 Pa. -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <rhopgradient value="2" />
            <hswl value="0" auto="true" units_comment="m" />
            <gamma value="7" />
            <speedsystem value="4" auto="false" units_comment="m/s" />
            <coefsound value="10" />
            <speedsound value="0" auto="true" units_comment="m/s" />
            <coefh value="1.0" comment="h = coefh*sqrt(2)*dp in 2-D" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.01" units_comment="m">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.3" y="0" z="-0.05" />
                <pointmax x="1.05" y="0" z="0.75" />
            </definition>
            <commands>
                <mainlist>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-0.1" z="0" />
                        <size x="1" y="0.2" z="0.5" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>bottom | right</boxfill>
                        <point x="-0.2" y="-0.1" z="0" />
                        <size x="1.2" y="0.2" z="0.7" />
                        <layers vdp="0,1,2" />
                    </drawbox>
                    <setmkbound mk="10" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.04" y="-0.1" z="0.02" />
                        <size x="0.04" y="0.2" z="0.68" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="10">
                <begin mov="1" start="0" />
                <mvrect id="1" duration="10">
                    <vel x="0.1" y="0" z="0" units_comment="m/s" />
                </mvrect>
            </objreal>
        </motion>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="Symplectic" />
            <parameter key="Kernel" value="2" comment="Wendland" />
            <parameter key="ViscoTreatment" value="1" comment="artificial" />
            <parameter key="Visco" value="0.01" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="Shifting" value="0" />
            <parameter key="TimeMax" value="0.1" units_comment="s" />
            <parameter key="TimeOut" value="0.001" units_comment="s" />
        </parameters>
    </execution>
</case>
