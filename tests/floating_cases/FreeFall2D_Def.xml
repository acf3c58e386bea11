<?xml version="1.0" encoding="UTF-8" ?>
<!--
  FreeFall2D: a 2-D floating box (0.1 x 0.06 m, density 500) released from rest with nothing
  to touch: it must fall as the discrete rigid-body update predicts (solver-numerics.md 4) and,
  to O(dt), as g t^2 / 2.
    no walls; one water particle 0.5 m away (the solver wants fluid) falls freely beside it: with
    no neighbour it gets no pressure, no density change (whatever the density diffusion: the case
    runs the Fourtakas DDT of the other floating tests, so that they share one compiled pass) and
    never comes near the body
    the simulation domain reaches 1 m below the particles (simulationdomain)
    speed of sound fixed at 100 m/s: 10 v_max stays below it up to v = 10 m/s, so every step
    after the first (h / cs0) has dt = CFL h / cs0
-->
<case>
    <casedef>
        <constantsdef>
            <lattice bound="1" fluid="1" />
            <rhopgradient value="1" />
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="100" auto="false" />
            <coefh value="1.0" />
            <cflnumber value="0.2" />
            <h value="0" auto="true" />
            <b value="0" auto="true" />
            <massbound value="0" auto="true" />
            <massfluid value="0" auto="true" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.01">
                <pointmin x="-0.1" y="0" z="-0.1" />
                <pointmax x="0.8" y="0" z="0.3" />
            </definition>
            <commands>
                <mainlist>
                    <setshapemode>actual | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawpoint x="0.65" y="0" z="0.03" />
                    <setmkbound mk="50" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.0" y="-0.1" z="0.0" />
                        <size x="0.1" y="0.2" z="0.06" />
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
            <parameter key="RigidAlgorithm" value="1" />
            <parameter key="TimeMax" value="0.3" />
            <parameter key="TimeOut" value="0.05" />
            <simulationdomain>
                <posmin x="default" y="default" z="default - 1" />
                <posmax x="default" y="default" z="default" />
            </simulationdomain>
        </parameters>
    </execution>
</case>
