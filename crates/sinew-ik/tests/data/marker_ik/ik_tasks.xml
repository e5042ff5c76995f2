<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40600">
	<IKTaskSet>
		<objects>
			<IKMarkerTask name="R.Clavicle">
				<!--Whether or not this task will be used during inverse kinematics solve, default is true.-->
				<apply>true</apply>
				<!--Weight given to the task when solving inverse kinematics problems, default is 0.-->
				<weight>1</weight>
			</IKMarkerTask>
			<IKMarkerTask name="C7">
				<!--Whether or not this task will be used during inverse kinematics solve, default is true.-->
				<apply>true</apply>
				<!--Weight given to the task when solving inverse kinematics problems, default is 0.-->
				<weight>1</weight>
			</IKMarkerTask>
			<IKMarkerTask name="R.Shoulder">
				<!--Whether or not this task will be used during inverse kinematics solve, default is true.-->
				<apply>true</apply>
				<!--Weight given to the task when solving inverse kinematics problems, default is 0.-->
				<weight>1</weight>
			</IKMarkerTask>
			<IKMarkerTask name="R.Bicep">
				<!--Whether or not this task will be used during inverse kinematics solve, default is true.-->
				<apply>true</apply>
				<!--Weight given to the task when solving inverse kinematics problems, default is 0.-->
				<weight>2</weight>
			</IKMarkerTask>
			<IKMarkerTask name="R.Elbow.Lateral">
				<!--Whether or not this task will be used during inverse kinematics solve, default is true.-->
				<apply>true</apply>
				<!--Weight given to the task when solving inverse kinematics problems, default is 0.-->
				<weight>5</weight>
			</IKMarkerTask>
			<IKMarkerTask name="R.Forearm">
				<!--Whether or not this task will be used during inverse kinematics solve, default is true.-->
				<apply>true</apply>
				<!--Weight given to the task when solving inverse kinematics problems, default is 0.-->
				<weight>1</weight>
			</IKMarkerTask>
			<IKMarkerTask name="R.Radius">
				<!--Whether or not this task will be used during inverse kinematics solve, default is true.-->
				<apply>true</apply>
				<!--Weight given to the task when solving inverse kinematics problems, default is 0.-->
				<weight>5</weight>
			</IKMarkerTask>
			<IKMarkerTask name="Handle">
				<!--Whether or not this task will be used during inverse kinematics solve, default is true.-->
				<apply>true</apply>
				<!--Weight given to the task when solving inverse kinematics problems, default is 0.-->
				<weight>10</weight>
			</IKMarkerTask>
			<IKMarkerTask name="R.Elbow.Medial">
				<!--Whether or not this task will be used during inverse kinematics solve, default is true.-->
				<apply>true</apply>
				<!--Weight given to the task when solving inverse kinematics problems, default is 0.-->
				<weight>5</weight>
			</IKMarkerTask>
			<IKMarkerTask name="R.Ulna">
				<!--Whether or not this task will be used during inverse kinematics solve, default is true.-->
				<apply>true</apply>
				<!--Weight given to the task when solving inverse kinematics problems, default is 0.-->
				<weight>5</weight>
			</IKMarkerTask>
		</objects>
		<groups />
	</IKTaskSet>
</OpenSimDocument>
