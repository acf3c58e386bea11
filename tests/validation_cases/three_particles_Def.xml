<?xml version="1.0" encoding="UTF-8" ?>
<!-- Three particles for one hand-computed Symplectic step (tests/test_validation_terms.py): fluid a
     (mkfluid 0, v = (0.3, 0, 0.1)) at the origin, fluid b (mkfluid 1,
     v = (-0.2, 0, 0.05)) at (0.012, 0.009), fixed boundary c at (-0.005, -0.02); h = 20 dp = 0.02,
     every pair within 2h.  cs0 = 10 m/s; dt fixed at 1e-4 s (DtIni = DtFixed).
     GenCase has no densityuniform yet: the test writes rho 1003 / 998 into Case.bi4. -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <rhopgradient value="1" />
            <hswl value="0" auto="true" units_comment="m" />
            <gamma value="7" />
            <speedsystem value="10" auto="false" units_comment="m/s" />
            <coefsound value="1" />
            <speedsound value="0" auto="true" units_comment="m/s" />
            <hdp value="20" comment="h = 20 dp = 0.02 m" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.001" units_comment="m">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.05" y="0" z="-0.05" />
                <pointmax x="0.05" y="0" z="0.05" />
            </definition>
            <commands>
                <mainlist>
                    <setmkfluid mk="0" />
                    <drawpoint x="0" y="0" z="0" />
                    <setmkfluid mk="1" />
                    <drawpoint x="0.012" y="0" z="0.009" />
                    <setmkbound mk="0" />
                    <drawpoint x="-0.005" y="0" z="-0.02" />
                </mainlist>
            </commands>
        </geometry>
        <initials>
            <velocity mkfluid="0" x="0.3" y="0" z="0.1" />
            <velocity mkfluid="1" x="-0.2" y="0" z="0.05" />
        </initials>
    </casedef>
    <execution>
        <parameters>
            <parameter key="SavePosDouble" value="1" />
            <parameter key="StepAlgorithm" value="2" comment="Symplectic" />
            <parameter key="Kernel" value="2" comment="Wendland" />
            <parameter key="ViscoTreatment" value="1" comment="artificial" />
            <parameter key="Visco" value="0.1" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="0" />
            <parameter key="Shifting" value="0" />
            <parameter key="DtIni" value="1e-4" units_comment="s" />
            <parameter key="DtFixed" value="1e-4" units_comment="s" />
            <parameter key="DtMin" value="1e-6" comment="below dt: no DtMin clamp" units_comment="s" />
            <parameter key="TimeMax" value="1" units_comment="s" />
            <parameter key="TimeOut" value="1" units_comment="s" />
        </parameters>
    </execution>
</case>
