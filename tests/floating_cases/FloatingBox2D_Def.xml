<?xml version="1.0" encoding="UTF-8" ?>
<!--
  FloatingBox2D: a 2-D box of density 500 (0.32 m wide, 0.16 m high, drawn half in the water) in a
  tank of still water; it must settle with half its height submerged and not drift sideways.
    tank 0.8 m wide (x = 0 .. 0.8), water 0.3 m deep, walls 0.5 m high, 3 wall layers
    box centred at x = 0.4 on the still-water line; width 2x the height keeps it upright
    (metacentric height B^2/(6H) - H/4 > 0)
    coarse dp 0.02 m: fast enough for the default test suite
-->
<case>
    <casedef>
        <constantsdef>
            <lattice bound="1" fluid="1" />
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <rhopgradient value="2" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1.0" />
            <cflnumber value="0.2" />
            <h value="0" auto="true" />
            <b value="0" auto="true" />
            <massbound value="0" auto="true" />
            <massfluid value="0" auto="true" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <predefinition>
                <newvarcte tankL="0.8" depth="0.3" tankH="0.5" boxB="0.32" boxH="0.16" />
            </predefinition>
            <definition dp="0.02">
                <pointmin x="-0.1" y="0" z="-0.1" />
                <pointmax x="#tankL+0.1" y="0" z="#tankH+0.1" />
            </definition>
            <commands>
                <mainlist>
                    <setshapemode>actual | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-0.1" z="0" />
                        <size x="#tankL" y="0.2" z="#depth" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>bottom | left | right</boxfill>
                        <point x="0" y="-0.1" z="0" />
                        <size x="#tankL" y="0.2" z="#tankH" />
                        <layers vdp="0,1,2" />
                    </drawbox>
                    <setmkbound mk="50" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#tankL/2-boxB/2" y="-0.1" z="#depth-boxH/2" />
                        <size x="#boxB" y="0.2" z="#boxH" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <floatings>
            <floating mkbound="50" rhopbody="500" />
        </floatings>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" />
            <parameter key="Kernel" value="2" />
            <parameter key="ViscoTreatment" value="1" />
            <parameter key="Visco" value="0.01" />
            <parameter key="DensityDT" value="2" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="RigidAlgorithm" value="1" />
            <parameter key="TimeMax" value="1.2" />
            <parameter key="TimeOut" value="0.02" />
            <simulationdomain>
                <posmin x="default" y="default" z="default" />
                <posmax x="default" y="default" z="default + 30%" />
            </simulationdomain>
        </parameters>
    </execution>
</case>
