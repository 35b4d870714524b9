<?xml version="1.0" encoding="utf-8"?>
<!-- Two FMUs of gangway-sim in the Open Simulation Platform: the vessel FMU
     turns the amc-irregular scenario's sea (JONSWAP Hs 2.5 m, Tp 8 s, seed 1)
     into the vessel's 6-DOF motion, and drives the gangway FMU through its
     vessel.* inputs. Both step every 10 ms (five of the gangway's 2 ms steps).
     Make the two FMUs beside this file first, as the README beside it says. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
    <StartTime>0.0</StartTime>
    <BaseStepSize>0.01</BaseStepSize>
    <Algorithm>fixedStep</Algorithm>
    <Simulators>
        <Simulator name="vessel" source="vessel.fmu" stepSize="0.01">
            <InitialValues>
                <InitialValue variable="scenario">
                    <String value="amc-irregular"/>
                </InitialValue>
            </InitialValues>
        </Simulator>
        <Simulator name="gangway" source="gangway.fmu" stepSize="0.01">
            <InitialValues>
                <InitialValue variable="scenario">
                    <String value="amc-irregular"/>
                </InitialValue>
                <!-- 2 = inputs: the vessel moves as the vessel FMU says -->
                <InitialValue variable="vessel_source">
                    <Integer value="2"/>
                </InitialValue>
            </InitialValues>
        </Simulator>
    </Simulators>
    <Connections>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof[0]"/>
            <Variable simulator="gangway" name="vessel.dof[0]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof[1]"/>
            <Variable simulator="gangway" name="vessel.dof[1]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof[2]"/>
            <Variable simulator="gangway" name="vessel.dof[2]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof[3]"/>
            <Variable simulator="gangway" name="vessel.dof[3]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof[4]"/>
            <Variable simulator="gangway" name="vessel.dof[4]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof[5]"/>
            <Variable simulator="gangway" name="vessel.dof[5]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_rate[0]"/>
            <Variable simulator="gangway" name="vessel.dof_rate[0]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_rate[1]"/>
            <Variable simulator="gangway" name="vessel.dof_rate[1]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_rate[2]"/>
            <Variable simulator="gangway" name="vessel.dof_rate[2]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_rate[3]"/>
            <Variable simulator="gangway" name="vessel.dof_rate[3]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_rate[4]"/>
            <Variable simulator="gangway" name="vessel.dof_rate[4]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_rate[5]"/>
            <Variable simulator="gangway" name="vessel.dof_rate[5]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_acc[0]"/>
            <Variable simulator="gangway" name="vessel.dof_acc[0]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_acc[1]"/>
            <Variable simulator="gangway" name="vessel.dof_acc[1]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_acc[2]"/>
            <Variable simulator="gangway" name="vessel.dof_acc[2]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_acc[3]"/>
            <Variable simulator="gangway" name="vessel.dof_acc[3]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_acc[4]"/>
            <Variable simulator="gangway" name="vessel.dof_acc[4]"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="vessel" name="vessel.dof_acc[5]"/>
            <Variable simulator="gangway" name="vessel.dof_acc[5]"/>
        </VariableConnection>
    </Connections>
</OspSystemStructure>
