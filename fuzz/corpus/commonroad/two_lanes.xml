<?xml version="1.0" ?>
<!-- Hand-made test scene: two lanes of two lanelets each, two obstacles, one planning problem.
     Right lane (lanelets 100, 101): right bound y = 0, left bound y = 4 -> centre y = 2, width 4.
     Left lane (lanelets 200, 201): right bound y = 4, left bound y = 7.5 -> centre y = 5.75, width 3.5.
     Lanelet 101 is written first (chaining must start from 100, which has no predecessor) and its
     bounds have different point counts (3 left, 4 right, at different stations): resampled at the
     union of the stations, its centre points lie at x = 50, 60, 75, 90, 100. -->
<commonRoad benchmarkID="TEST_two-lanes-1" commonRoadVersion="2020a" timeStepSize="0.1">
  <lanelet id="101">
    <leftBound>
      <point><x>50</x><y>4</y></point>
      <point><x>90</x><y>4</y></point>
      <point><x>100</x><y>4</y></point>
    </leftBound>
    <rightBound>
      <point><x>50</x><y>0</y></point>
      <point><x>60</x><y>0</y></point>
      <point><x>75</x><y>0</y></point>
      <point><x>100</x><y>0</y></point>
    </rightBound>
    <predecessor ref="100"/>
    <adjacentLeft ref="201" drivingDir="same"/>
  </lanelet>
  <lanelet id="100">
    <leftBound>
      <point><x>0</x><y>4</y></point>
      <point><x>25</x><y>4</y></point>
      <point><x>50</x><y>4</y></point>
    </leftBound>
    <rightBound>
      <point><x>0</x><y>0</y></point>
      <point><x>25</x><y>0</y></point>
      <point><x>50</x><y>0</y></point>
    </rightBound>
    <successor ref="101"/>
    <adjacentLeft ref="200" drivingDir="same"/>
  </lanelet>
  <lanelet id="200">
    <leftBound>
      <point><x>0</x><y>7.5</y></point>
      <point><x>50</x><y>7.5</y></point>
    </leftBound>
    <rightBound>
      <point><x>0</x><y>4</y></point>
      <point><x>50</x><y>4</y></point>
    </rightBound>
    <successor ref="201"/>
    <adjacentRight ref="100" drivingDir="same"/>
  </lanelet>
  <lanelet id="201">
    <leftBound>
      <point><x>50</x><y>7.5</y></point>
      <point><x>100</x><y>7.5</y></point>
    </leftBound>
    <rightBound>
      <point><x>50</x><y>4</y></point>
      <point><x>100</x><y>4</y></point>
    </rightBound>
    <predecessor ref="200"/>
    <adjacentRight ref="101" drivingDir="same"/>
  </lanelet>
  <dynamicObstacle id="7">
    <type>car</type>
    <shape><rectangle><length>4.5</length><width>1.8</width></rectangle></shape>
    <initialState>
      <position><point><x>10</x><y>2</y></point></position>
      <orientation><exact>0.01</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>10</exact></velocity>
      <acceleration><exact>0.5</exact></acceleration>
    </initialState>
    <trajectory>
      <state>
        <position><point><x>12.01</x><y>2.02</y></point></position>
        <orientation><exact>0.02</exact></orientation>
        <time><exact>2</exact></time>
        <velocity><exact>10.1</exact></velocity>
        <acceleration><exact>0.4</exact></acceleration>
      </state>
      <state>
        <position><point><x>11.0025</x><y>2.01</y></point></position>
        <orientation><exact>0.015</exact></orientation>
        <time><exact>1</exact></time>
        <velocity><exact>10.05</exact></velocity>
        <acceleration><exact>0.45</exact></acceleration>
      </state>
    </trajectory>
  </dynamicObstacle>
  <dynamicObstacle id="8">
    <type>truck</type>
    <shape><rectangle><length>12</length><width>2.5</width></rectangle></shape>
    <initialState>
      <position><point><x>30</x><y>5.75</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>1</exact></time>
      <velocity><exact>8</exact></velocity>
    </initialState>
    <trajectory>
      <state>
        <position><point><x>30.8</x><y>5.75</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>2</exact></time>
        <velocity><exact>8</exact></velocity>
      </state>
      <state>
        <position><point><x>31.6</x><y>5.7</y></point></position>
        <orientation><exact>-0.01</exact></orientation>
        <time><exact>3</exact></time>
        <velocity><exact>7.9</exact></velocity>
      </state>
    </trajectory>
  </dynamicObstacle>
  <planningProblem id="1">
    <initialState>
      <position><point><x>25</x><y>2.1</y></point></position>
      <velocity><exact>12</exact></velocity>
      <orientation><exact>0</exact></orientation>
      <yawRate><exact>0.024</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
      <time><exact>0</exact></time>
    </initialState>
    <goalState>
      <position><lanelet ref="201"/></position>
      <time><intervalStart>40</intervalStart><intervalEnd>50</intervalEnd></time>
    </goalState>
  </planningProblem>
</commonRoad>
