<?xml version="1.0" encoding="UTF-8"?>
<LandXML xmlns="http://www.inframodel.fi/inframodel" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
         xsi:schemaLocation="http://www.inframodel.fi/inframodel https://buildingsmart.fi/infra/schema/4.0.3/inframodel.xsd"
         date="2022-11-03" time="14:15:16" version="1.2" language="finnish" readOnly="false">
  <FeatureDictionary name="inframodel" version="4.0.3">
    <DocFileRef name="Inframodel extensions"
                location="https://buildingsmart.fi/infra/inframodel/pages/extensions.html"/>
  </FeatureDictionary>
  <Units>
    <Metric areaUnit="squareMeter" linearUnit="meter" volumeUnit="cubicMeter" temperatureUnit="celsius"
            pressureUnit="HPA" diameterUnit="meter" widthUnit="meter" heightUnit="meter"
            velocityUnit="kilometersPerHour" angularUnit="grads" directionUnit="grads"
            elevationUnit="meter"></Metric>
  </Units>
  <CoordinateSystem name="KKJ / Finland zone 2" rotationAngle="0" epsgCode="2392"/>
  <Project name="TEST_Clothoid_and_parabola" desc="Test IM - clothoid and parabola">
    <Feature code="IM_codings" source="inframodel" name="classcodings">
      <Property label="terrainCoding" value="InfraBIM"></Property>
      <Property label="infraCoding" value="InfraBIM"></Property>
    </Feature>
  </Project>
  <Application name="Geoviite Test" desc="Geoviite test data"
               manufacturer="Geoviite test" manufacturerURL="http://vayla.fi" version="1.2.3">
    <Author createdBy="Geoviite" createdByEmail="geoviite-test@geoviite-test.fi" company="Geoviite"
            companyURL="vayla.fi" timeStamp="2022-11-03T14:15:16"></Author>
  </Application>
  <Alignments name="001" desc="Test alignment" state="proposed">
    <Alignment name="1" desc="1" oID="1" state="proposed" staStart="0.000000" length="18901.845000">
      <CoordGeom>
        <Line dir="238.048438" length="772.019000" staStart="0.000000" name="SA" oID="1">
          <Start>6664178.112000 2501278.511000</Start>
          <End>6663539.920000 2500844.086000</End>
        </Line>
        <Spiral staStart="772.019503" length="180.000000" radiusStart="INF" radiusEnd="802.000000" rot="cw"
                spiType="clothoid" constant="379.947000" dirStart="238.048438" dirEnd="245.192550" name="CA1"
                oID="2">
          <Start>6663539.920000 2500844.086000</Start>
          <PI>6663440.653644 2500776.514186</PI>
          <End>6663395.095000 2500737.364500</End>
        </Spiral>
        <Curve rot="cw" length="125.744000" radius="802.000000" chord="125.615211" staStart="952.019000"
               name="KA" oID="3">
          <Start>6663395.095000 2500737.364500</Start>
          <Center>6663917.795000 2500129.097000</Center>
          <End>6663306.527500 2500648.286000</End>
        </Curve>
        <Spiral staStart="1077.763237" length="178.000000" radiusStart="802.000000" radiusEnd="INF" rot="cw"
                spiType="clothoid" constant="377.831000" dirStart="255.173986" dirEnd="262.238719" name="CA2"
                oID="4">
          <Start>6663306.527500 2500648.286000</Start>
          <PI>6663268.073339 2500603.011996</PI>
          <End>6663201.697000 2500504.550000</End>
        </Spiral>
        <Line dir="262.238719" length="1517.069000" staStart="1255.763000" name="S" oID="5">
          <Start>6663201.697000 2500504.550000</Start>
          <End>6662353.689000 2499246.623000</End>
        </Line>
        <Spiral staStart="2772.831858" length="132.000000" radiusStart="INF" radiusEnd="1070.000000" rot="ccw"
                spiType="clothoid" constant="375.819000" dirStart="262.238719" dirEnd="258.311905" name="C11"
                oID="6">
          <Start>6662353.689000 2499246.623000</Start>
          <PI>6662304.489068 2499173.640314</PI>
          <End>6662277.682000 2499138.729000</End>
        </Spiral>
        <Curve rot="ccw" length="37.654000" radius="1070.000000" chord="37.651564" staStart="2904.832000"
               name="K1" oID="7">
          <Start>6662277.682000 2499138.729000</Start>
          <Center>6661429.013000 2499790.389000</Center>
          <End>6662254.229000 2499109.274000</End>
        </Curve>
        <Spiral staStart="2942.485061" length="135.000000" radiusStart="1070.000000" radiusEnd="INF" rot="ccw"
                spiType="clothoid" constant="380.066000" dirStart="256.071626" dirEnd="252.055567" name="C12"
                oID="8">
          <Start>6662254.229000 2499109.274000</Start>
          <PI>6662225.572484 2499074.554762</PI>
          <End>6662164.008500 2499008.881000</End>
        </Spiral>
        <Line dir="252.055567" length="157.779000" staStart="3077.486000" name="S2" oID="9">
          <Start>6662164.008500 2499008.881000</Start>
          <End>6662056.102000 2498893.771000</End>
        </Line>
        <Spiral staStart="3235.264721" length="174.000000" radiusStart="INF" radiusEnd="806.000000" rot="cw"
                spiType="clothoid" constant="374.492000" dirStart="252.055567" dirEnd="258.927270" name="C21"
                oID="10">
          <Start>6662056.102000 2498893.771000</Start>
          <PI>6661976.721885 2498809.091769</PI>
          <End>6661941.804000 2498762.696000</End>
        </Spiral>
        <Curve rot="cw" length="204.018000" radius="806.000000" chord="203.473678" staStart="3409.265000"
               name="K2" oID="11">
          <Start>6661941.804000 2498762.696000</Start>
          <Center>6662585.797000 2498278.021000</Center>
          <End>6661840.948000 2498585.977000</End>
        </Curve>
        <Spiral staStart="3613.282843" length="174.000000" radiusStart="806.000000" radiusEnd="INF" rot="cw"
                spiType="clothoid" constant="374.492000" dirStart="275.041617" dirEnd="281.913319" name="C22"
                oID="12">
          <Start>6661840.948000 2498585.977000</Start>
          <PI>6661818.761763 2498532.315493</PI>
          <End>6661786.228000 2498420.900000</End>
        </Spiral>
        <Line dir="281.913319" length="105.651000" staStart="3787.283000" name="S3" oID="13">
          <Start>6661786.228000 2498420.900000</Start>
          <End>6661756.614000 2498319.485000</End>
        </Line>
        <Spiral staStart="3892.933326" length="166.000000" radiusStart="INF" radiusEnd="805.000000" rot="ccw"
                spiType="clothoid" constant="365.554000" dirStart="281.913319" dirEnd="275.349413" name="C31"
                oID="14">
          <Start>6661756.614000 2498319.485000</Start>
          <PI>6661725.576307 2498213.192969</PI>
          <End>6661704.662000 2498161.907000</End>
        </Spiral>
        <Curve rot="ccw" length="80.612000" radius="805.000000" chord="80.578788" staStart="4058.934000"
               name="K3" oID="15">
          <Start>6661704.662000 2498161.907000</Start>
          <Center>6660959.259000 2498465.881000</Center>
          <End>6661670.539000 2498088.910000</End>
        </Curve>
        <Spiral staStart="4139.546653" length="166.000000" radiusStart="805.000000" radiusEnd="INF" rot="ccw"
                spiType="clothoid" constant="365.554000" dirStart="268.974337" dirEnd="262.410431" name="C32"
                oID="16">
          <Start>6661670.539000 2498088.910000</Start>
          <PI>6661644.600959 2498039.969282</PI>
          <End>6661582.954000 2497947.988500</End>
        </Spiral>
        <Line dir="262.410431" length="121.133000" staStart="4305.546000" name="S4" oID="17">
          <Start>6661582.954000 2497947.988500</Start>
          <End>6661515.514000 2497847.364500</End>
        </Line>
        <Spiral staStart="4426.679575" length="48.000000" radiusStart="INF" radiusEnd="2930.000000" rot="ccw"
                spiType="clothoid" constant="375.020000" dirStart="262.410431" dirEnd="261.888967" name="C41"
                oID="18">
          <Start>6661515.514000 2497847.364500</Start>
          <PI>6661497.697437 2497820.781171</PI>
          <End>6661488.682000 2497807.565000</End>
        </Spiral>
        <Curve rot="ccw" length="265.937000" radius="2930.000000" chord="265.846437" staStart="4474.679000"
               name="K4" oID="19">
          <Start>6661488.682000 2497807.565000</Start>
          <Center>6659068.212000 2499458.693000</Center>
          <End>6661329.062000 2497594.972000</End>
        </Curve>
        <Spiral staStart="4740.616500" length="48.000000" radiusStart="2930.000000" radiusEnd="INF" rot="ccw"
                spiType="clothoid" constant="375.020000" dirStart="256.110777" dirEnd="255.589314" name="C42"
                oID="20">
          <Start>6661329.062000 2497594.972000</Start>
          <PI>6661318.926629 2497582.676943</PI>
          <End>6661298.328000 2497558.102000</End>
        </Spiral>
        <Line dir="255.589313" length="82.174000" staStart="4788.616000" name="S5" oID="21">
          <Start>6661298.328000 2497558.102000</Start>
          <End>6661245.541000 2497495.124500</End>
        </Line>
      </CoordGeom>
      <Cant name="1" desc="1" gauge="1.524" rotationPoint="insideRail">
        <CantStation station="772.019000" appliedCant="0.000000" curvature="cw"/>
        <CantStation station="952.019000" appliedCant="0.150000" curvature="cw"/>
        <CantStation station="1077.763000" appliedCant="0.150000" curvature="cw"/>
        <CantStation station="1255.763000" appliedCant="0.000000" curvature="ccw"/>
        <CantStation station="2772.832000" appliedCant="0.000000" curvature="ccw"/>
        <CantStation station="2904.832000" appliedCant="0.110000" curvature="ccw"/>
        <CantStation station="2942.486000" appliedCant="0.110000" curvature="ccw"/>
        <CantStation station="3077.486000" appliedCant="0.000000" curvature="ccw"/>
        <CantStation station="3235.265000" appliedCant="0.000000" curvature="cw"/>
        <CantStation station="3409.265000" appliedCant="0.135000" curvature="cw"/>
        <CantStation station="3613.283000" appliedCant="0.135000" curvature="cw"/>
        <CantStation station="3787.283000" appliedCant="0.000000" curvature="ccw"/>
        <CantStation station="3892.934000" appliedCant="0.000000" curvature="ccw"/>
        <CantStation station="4058.934000" appliedCant="0.135000" curvature="ccw"/>
        <CantStation station="4139.546000" appliedCant="0.135000" curvature="ccw"/>
        <CantStation station="4305.546000" appliedCant="0.000000" curvature="ccw"/>
        <CantStation station="4426.679000" appliedCant="0.000000" curvature="ccw"/>
        <CantStation station="4474.679000" appliedCant="0.040000" curvature="ccw"/>
        <CantStation station="4740.616000" appliedCant="0.040000" curvature="ccw"/>
        <CantStation station="4788.616000" appliedCant="0.000000" curvature="ccw"/>
      </Cant>
    </Alignment>
  </Alignments>
</LandXML>
