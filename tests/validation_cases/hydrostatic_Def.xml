<?xml version="1.0" encoding="UTF-8" ?>
<!-- Hydrostatic tank (2-D): water 0.4 m wide, 0.3 m deep at rest in a tank with 3-layer DBC walls.
     Initial density from the water-column gradient (rhopgradient 2). dp here is the slow run's;
     the default test passes -dp:0.02. -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <rhopgradient value="2" />
            <hswl value="0" auto="true" units_comment="m" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" units_comment="m/s" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" units_comment="m/s" />
            <coefh value="1.0" comment="h = coefh*sqrt(2)*dp in 2-D" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.01" units_comment="m">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.05" y="0" z="-0.05" />
                <pointmax x="0.45" y="0" z="0.45" />
            </definition>
            <commands>
                <mainlist>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-0.1" z="0" />
                        <size x="0.4" y="0.2" z="0.3" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>bottom | left | right</boxfill>
                        <point x="0" y="-0.1" z="0" />
                        <size x="0.4" y="0.2" z="0.4" />
                        <layers vdp="0,1,2" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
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
            <parameter key="TimeMax" value="2.0" units_comment="s" />
            <parameter key="TimeOut" value="0.1" units_comment="s" />
            <parameter key="RhopOutMin" value="700" />
            <parameter key="RhopOutMax" value="1300" />
        </parameters>
    </execution>
</case>
