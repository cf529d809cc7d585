<?xml version="1.0" ?>
<!-- Hand-made scene for the Python tests: two straight lanes along +x from x = 0 to x = 300.
     Lanelet 1 (right lane): right bound y = 0, left bound y = 3.5 -> centre y = 1.75, width 3.5.
     Lanelet 2 (left lane):  right bound y = 3.5, left bound y = 7  -> centre y = 5.25, width 3.5.
     Vehicle 5 drives in the right lane 30 m ahead of the ego at 8 m/s (steps 0, 1, 2; dt 0.1 s);
     the planning problem (the ego) is at x = 20 in the right lane at 12 m/s, goal: lanelet 2. -->
<commonRoad benchmarkID="PYTEST_two-straight-lanes-1" commonRoadVersion="2020a" timeStepSize="0.1">
  <lanelet id="1">
    <leftBound>
      <point><x>0</x><y>3.5</y></point>
      <point><x>300</x><y>3.5</y></point>
    </leftBound>
    <rightBound>
      <point><x>0</x><y>0</y></point>
      <point><x>300</x><y>0</y></point>
    </rightBound>
    <adjacentLeft ref="2" drivingDir="same"/>
  </lanelet>
  <lanelet id="2">
    <leftBound>
      <point><x>0</x><y>7</y></point>
      <point><x>300</x><y>7</y></point>
    </leftBound>
    <rightBound>
      <point><x>0</x><y>3.5</y></point>
      <point><x>300</x><y>3.5</y></point>
    </rightBound>
    <adjacentRight ref="1" drivingDir="same"/>
  </lanelet>
  <dynamicObstacle id="5">
    <type>car</type>
    <shape><rectangle><length>4.5</length><width>1.8</width></rectangle></shape>
    <initialState>
      <position><point><x>50</x><y>1.75</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>8</exact></velocity>
    </initialState>
    <trajectory>
      <state>
        <position><point><x>50.8</x><y>1.75</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>1</exact></time>
        <velocity><exact>8</exact></velocity>
      </state>
      <state>
        <position><point><x>51.6</x><y>1.75</y></point></position>
        <orientation><exact>0</exact></orientation>
        <time><exact>2</exact></time>
        <velocity><exact>8</exact></velocity>
      </state>
    </trajectory>
  </dynamicObstacle>
  <planningProblem id="9">
    <initialState>
      <position><point><x>20</x><y>1.75</y></point></position>
      <velocity><exact>12</exact></velocity>
      <orientation><exact>0</exact></orientation>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
      <time><exact>0</exact></time>
    </initialState>
    <goalState>
      <position><lanelet ref="2"/></position>
      <time><intervalStart>30</intervalStart><intervalEnd>50</intervalEnd></time>
    </goalState>
  </planningProblem>
</commonRoad>
